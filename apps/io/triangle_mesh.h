#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace copvk::io {

// The largest mesh copvk reads (docs/format.md, "Untrusted input"), checked as it is read:
// about 15 times the largest scanned object of the shared data, far beyond what the renderer
// fits in reasonable time, and small enough that a hostile count cannot exhaust memory.
inline constexpr std::size_t kMaxMeshVertices = 250'000;
inline constexpr std::size_t kMaxMeshFaces = 250'000;
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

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
