# copvk_hit: the HIT bundle format (docs/format.md): loading and validation.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_hit STATIC
  problems.cpp
  json_fields.cpp
  hand_topology.cpp
  load_bundle.cpp
  load_bundle_frames.cpp
  load_bundle_timeline.cpp
  bundle_digest.cpp
  published_timelines.cpp
  grasp_timeline.cpp
  ground_truth_geometry.cpp
  fingertip_gaps.cpp
  timeline.cpp
  grasp_priors_file.cpp
  object_mesh.cpp)
add_library(copvk::hit ALIAS copvk_hit)
target_include_directories(copvk_hit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(copvk_hit PUBLIC copvk::cop copvk::io copvk::optim nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)
target_compile_options(copvk_hit PRIVATE -Wall -Wextra)
