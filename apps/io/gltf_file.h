#pragma once
// Reads a glTF 2.0 file (.gltf with external or embedded buffers, or .glb) into tinygltf's
// model, inside the file's own folder: buffers may not name files elsewhere or non-regular
// files, nothing is written, images are not decoded (missing ones are warned about).
#include <filesystem>
#include <string>
#include <vector>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace copvk::io {

tinygltf::Model read_gltf_model(const std::filesystem::path& path,
                                std::vector<std::string>* warnings);

}  // namespace copvk::io
