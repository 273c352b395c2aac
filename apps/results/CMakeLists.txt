# copvk_results: what a run writes into its output directory (docs/format.md, "Outputs").
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(results SOURCES
  poses_file.cpp
  read_poses.cpp
  overlay.cpp
  scene_glb.cpp
  run_files.cpp
  progress.cpp
  PUBLIC copvk::hit nlohmann_json::nlohmann_json
  PRIVATE Eigen3::Eigen)
