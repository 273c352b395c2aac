# copvk_hit: the HIT bundle format (docs/format.md): loading and validation.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(hit SOURCES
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
  object_mesh.cpp
  PUBLIC copvk::cop copvk::io copvk::optim nlohmann_json::nlohmann_json
  PRIVATE Eigen3::Eigen)
