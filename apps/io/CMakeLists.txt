# copvk_io: mesh (OBJ, glTF) and image readers/writers for the command-line tools and tests.
# Debian 12's OpenImageIO CMake config names /usr/include/opencv4, which only exists with
# libopencv-dev installed; its pkg-config file has no such problem.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(ZLIB REQUIRED)  # tiny_gltf.h includes <nlohmann/json.hpp>
find_package(OpenSSL REQUIRED)  # SHA-256 of bundles (io/sha256.h)

copvk_app_library(io SOURCES
  atomic_file.cpp
  output_lock.cpp
  staged_directory.cpp
  image_io.cpp
  input_file.cpp
  load_mesh.cpp
  mesh_gltf.cpp
  gltf_accessor.cpp
  webxr_hand_io.cpp
  gltf_file.cpp
  mesh_obj.cpp
  npy.cpp
  npz.cpp
  sha256.cpp
  mano_io.cpp
  umetrack_io.cpp
  hot3d_io.cpp
  write_obj.cpp
  PUBLIC copvk::engine copvk::optim
  PRIVATE PkgConfig::OIIO nlohmann_json::nlohmann_json ZLIB::ZLIB OpenSSL::Crypto)
# tinygltf is compiled from its header in gltf_file.cpp (TINYGLTF_IMPLEMENTATION), without
# stb_image, so the prebuilt libtinygltf is not linked. It stays out of unity batches, where
# another source could include the header first without the implementation.
target_include_directories(copvk_io SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
set_source_files_properties(gltf_file.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
