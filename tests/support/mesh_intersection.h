#pragma once
// Exact mesh oracles for tests: triangle-triangle intersection (Moller's interval test, coplanar
// pairs in 2D), the count of a mesh's self-intersections and its generalised winding number.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace copvk::test {

using Triangle = std::array<Eigen::Vector3d, 3>;

// A triangle mesh: V x 3 positions and F x 3 vertex indices.
struct Surface {
  std::span<const double> vertices;
  std::span<const std::uint32_t> faces;
};

Triangle triangle(std::span<const double> xyz, std::span<const std::uint32_t> faces, std::size_t f);
bool triangles_intersect(const Triangle& P, const Triangle& Q);
// Intersecting pairs among all pairs of faces that share no vertex.
std::size_t self_intersections(const Surface& mesh);
// The generalised winding number of the mesh about p (1 inside, 0 outside).
double winding_number(const Surface& mesh, const Eigen::Vector3d& p);

}  // namespace copvk::test
