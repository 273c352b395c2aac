# copvk_results: what a run writes into its output directory (docs/format.md, "Outputs").
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_results STATIC
  poses_file.cpp
  read_poses.cpp
  overlay.cpp
  scene_glb.cpp
  run_files.cpp
  progress.cpp)
add_library(copvk::results ALIAS copvk_results)
target_include_directories(copvk_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_results PUBLIC copvk::hit nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)
target_compile_options(copvk_results PRIVATE -Wall -Wextra)
