# copvk_hot3d: HOT3D recordings as HIT bundles (`copvk import-hot3d-sample`, docs/hot3d_sample.md).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_hot3d STATIC
  sample.cpp
  object_models.cpp
  hand_contacts.cpp
  import_bundle.cpp)
add_library(copvk::hot3d ALIAS copvk_hot3d)
target_include_directories(copvk_hot3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_hot3d PUBLIC copvk::engine copvk::optim copvk::io copvk::hit
                      copvk::synth nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_options(copvk_hot3d PRIVATE -Wall -Wextra)
