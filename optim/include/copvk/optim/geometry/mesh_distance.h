#pragma once
// Distances from points to a triangle mesh, and which points lie inside it (generalized winding
// number, Jacobson et al. 2013: exact for closed meshes, and a graceful "mostly enclosed" answer
// for open ones — a point counts as inside where the winding number exceeds 1/2). Distances
// search a bounding-box hierarchy of the triangles; the winding number sums over all of them.
// For generating data and for metrics, not a hot loop.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

class MeshDistance {
 public:
  MeshDistance(std::span<const double> vertices, std::span<const std::uint32_t> faces);

  double unsigned_distance(const Eigen::Vector3d& p, Eigen::Vector3d* closest = nullptr) const;
  double winding_number(const Eigen::Vector3d& p) const;
  bool inside(const Eigen::Vector3d& p) const;
  // Negative inside.
  double signed_distance(const Eigen::Vector3d& p) const;
  // Whether the signed distance is at most `threshold` (>= 0), without computing it exactly.
  bool within(const Eigen::Vector3d& p, double threshold) const;
  // Whether the unsigned distance is at most `threshold`.
  bool near_surface(const Eigen::Vector3d& p, double threshold) const;

 private:
  // A node of the hierarchy: the box of its triangles. A leaf holds `count` > 0 of them,
  // order_[first, first + count); an inner node (count 0) has its children at nodes_[first] and
  // nodes_[first + 1].
  struct Node {
    Eigen::Vector3d lo, hi;
    std::uint32_t first = 0, count = 0;
  };
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end);
  Eigen::Vector3d closest_on(const Eigen::Vector3d& p, std::uint32_t face) const;

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::uint32_t> faces_;
  std::vector<Eigen::Vector3d> face_lo_, face_hi_;  // per triangle
  std::vector<std::uint32_t> order_;                // triangles in leaf order
  std::vector<Node> nodes_;                         // nodes_[0] is the root
};

// The closest point of triangle (a, b, c) to p.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace copvk
