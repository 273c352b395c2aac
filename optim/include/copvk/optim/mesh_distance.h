#pragma once
// Distances from points to a triangle mesh, and which points lie inside it (generalized winding
// number, Jacobson et al. 2013: exact for closed meshes, and a graceful "mostly enclosed" answer
// for open ones — a point counts as inside where the winding number exceeds 1/2). Brute force
// over the triangles behind an axis-aligned box test: for generating data and for metrics, not a
// hot loop.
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
  // Squared distance from p to the bounding box of triangle `face`: a lower bound on its distance.
  double box_distance2(const Eigen::Vector3d& p, std::size_t face) const;

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::uint32_t> faces_;
  Eigen::Vector3d lo_, hi_;
  std::vector<Eigen::Vector3d> face_lo_, face_hi_;  // per triangle
};

// The closest point of triangle (a, b, c) to p.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace copvk
