#include "copvk/optim/geometry/mesh_simplification.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "copvk/engine/error.h"

namespace copvk {

SimplifiedMesh simplified_mesh(const ObjectMesh& mesh, double face_fraction, double max_error) {
  if (!(face_fraction > 0))
    fail_input("mesh simplification: face fraction " + std::to_string(face_fraction) +
               "; expected a number above 0");
  if (!(std::isfinite(max_error) && max_error >= 0))
    fail_input("mesh simplification: error bound " + std::to_string(max_error) +
               "; expected a finite number >= 0");
  const std::size_t vertices = mesh.vertices.size() / 3;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    if (mesh.faces[i] >= vertices)
      fail_input("mesh simplification: face " + std::to_string(i / 3) + " refers to vertex " +
                 std::to_string(mesh.faces[i]) + "; the mesh has " + std::to_string(vertices));
  if (mesh.normals.size() != mesh.vertices.size())
    fail_input("mesh simplification: " + std::to_string(mesh.normals.size() / 3) + " normals for " +
               std::to_string(vertices) + " vertices; expected one per vertex");
  if (face_fraction >= 1 || mesh.faces.empty()) return {mesh, 0.0};
  const std::size_t target = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(face_fraction * double(mesh.faces.size() / 3))));
  std::vector<std::uint32_t> indices(mesh.faces.size());
  float error = 0;
  indices.resize(meshopt_simplify(indices.data(), mesh.faces.data(), mesh.faces.size(),
                                  mesh.vertices.data(), vertices, 3 * sizeof(float), 3 * target,
                                  float(max_error), 0, &error));
  if (indices.empty()) return {mesh, 0.0};

  constexpr std::uint32_t kUnused = ~0u;
  std::vector<std::uint32_t> renumbered(vertices, kUnused);
  for (std::uint32_t i : indices) renumbered[i] = 0;
  SimplifiedMesh out;
  out.error = error;
  for (std::size_t v = 0; v < vertices; ++v) {
    if (renumbered[v] == kUnused) continue;
    renumbered[v] = static_cast<std::uint32_t>(out.mesh.vertices.size() / 3);
    for (int a = 0; a < 3; ++a) {
      out.mesh.vertices.push_back(mesh.vertices[3 * v + a]);
      out.mesh.normals.push_back(mesh.normals[3 * v + a]);
    }
  }
  out.mesh.faces.reserve(indices.size());
  for (std::uint32_t i : indices) out.mesh.faces.push_back(renumbered[i]);
  return out;
}

}  // namespace copvk
