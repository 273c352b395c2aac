#pragma once
#include <cstddef>
#include <vector>

#include "io/triangle_mesh.h"

namespace copvk::test {

// Vertex i of `mesh` as {x, y, z}, for comparing with expected coordinates.
inline std::vector<float> vertex(const io::TriangleMesh& mesh, std::size_t i) {
  return {mesh.vertices[3 * i], mesh.vertices[3 * i + 1], mesh.vertices[3 * i + 2]};
}

}  // namespace copvk::test
