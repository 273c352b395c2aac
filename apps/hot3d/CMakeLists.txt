# copvk_hot3d: HOT3D recordings as HIT bundles (`copvk import-hot3d-sample`, docs/hot3d_sample.md).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(hot3d SOURCES
  sample.cpp
  object_models.cpp
  hand_contacts.cpp
  import_bundle.cpp
  PUBLIC copvk::engine copvk::optim copvk::io copvk::hit copvk::synth nlohmann_json::nlohmann_json
         Eigen3::Eigen)
