# copvk_synth: the synthetic HIT generator (`copvk synth`, docs/synthetic.md).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(synth SOURCES
  objects.cpp
  timeline_plan.cpp
  hand_rig.cpp
  story.cpp
  story_grasp.cpp
  noise.cpp
  frame_renderer.cpp
  frame_files.cpp
  generator.cpp
  PUBLIC copvk::engine copvk::optim copvk::io copvk::hit nlohmann_json::nlohmann_json Eigen3::Eigen)
