#include <algorithm>
#include <cctype>

#include "io/errors.h"
#include "io/triangle_mesh.h"

namespace copvk::io {

TriangleMesh load_mesh(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return load_obj(path, warnings);
  if (ext == ".gltf" || ext == ".glb") return load_gltf(path, warnings);
  if (ext.empty()) fail_file(path, "mesh file has no extension (expected .obj, .gltf or .glb)");
  fail_file(path, "unsupported mesh format '" + ext + "' (expected .obj, .gltf or .glb)");
}

}  // namespace copvk::io
