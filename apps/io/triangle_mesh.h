#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace copvk::io {

struct TriangleMesh {
  std::vector<float> vertices;       // x y z per vertex
  std::vector<std::uint32_t> faces;  // three vertex indices per triangle, 0-based

  std::size_t vertex_count() const { return vertices.size() / 3; }
  std::size_t face_count() const { return faces.size() / 3; }
};

// Loads a triangle mesh, choosing the reader by extension (.obj, .gltf, .glb; any case).
// Problems that do not stop the load (a missing material library or texture) are appended to
// `warnings` when it is given. Throws copvk::Error (InvalidInput) naming the file otherwise.
TriangleMesh load_mesh(const std::filesystem::path& path,
                       std::vector<std::string>* warnings = nullptr);

// The format-specific readers behind load_mesh.
TriangleMesh load_obj(const std::filesystem::path& path, std::vector<std::string>* warnings);
TriangleMesh load_gltf(const std::filesystem::path& path, std::vector<std::string>* warnings);

// Writes `mesh` as a Wavefront OBJ (vertices with 9 significant digits, 1-based faces),
// atomically.
void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace copvk::io
