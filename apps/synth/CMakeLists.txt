# copvk_synth: the synthetic HIT generator (`copvk synth`, docs/synthetic.md).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_synth STATIC
  objects.cpp
  timeline_plan.cpp
  hand_rig.cpp
  story.cpp
  story_grasp.cpp
  noise.cpp
  frame_renderer.cpp
  frame_files.cpp
  generator.cpp)
add_library(copvk::synth ALIAS copvk_synth)
target_include_directories(copvk_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_synth PUBLIC copvk::engine copvk::optim copvk::io copvk::hit
                      nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_options(copvk_synth PRIVATE -Wall -Wextra)
