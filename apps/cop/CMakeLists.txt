# copvk_cop: COP along a timeline (`copvk run`): segment inputs, initialisations and the
# stable-grasp priors file, the visiting order with propagation, and the run's outputs.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_cop STATIC
  grasp_priors_file.cpp
  segment_input.cpp
  initialisations.cpp
  mask_fit.cpp
  unseen_hand_frames.cpp
  tracked_start.cpp
  cop_run.cpp
  run_outputs.cpp)
add_library(copvk::cop ALIAS copvk_cop)
target_include_directories(copvk_cop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_cop PUBLIC copvk::optim copvk::hit copvk::io copvk::results copvk::eval
                      nlohmann_json::nlohmann_json)
target_compile_options(copvk_cop PRIVATE -Wall -Wextra)
