#include "copvk/optim/mesh_distance.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace copvk {

MeshDistance::MeshDistance(std::span<const double> vertices, std::span<const std::uint32_t> faces)
    : faces_(faces.begin(), faces.end()) {
  if (vertices.size() % 3 != 0 || faces.size() % 3 != 0 || faces.empty())
    throw std::invalid_argument("mesh distance: expected xyz vertices and at least one triangle");
  for (std::size_t i = 0; i < vertices.size(); i += 3)
    vertices_.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
  for (std::uint32_t f : faces_)
    if (f >= vertices_.size())
      throw std::invalid_argument("mesh distance: face index out of range");
  lo_ = hi_ = vertices_[faces_[0]];
  for (std::uint32_t f : faces_) {
    lo_ = lo_.cwiseMin(vertices_[f]);
    hi_ = hi_.cwiseMax(vertices_[f]);
  }
  for (std::size_t f = 0; f < faces_.size(); f += 3) {
    const Eigen::Vector3d &a = vertices_[faces_[f]], &b = vertices_[faces_[f + 1]],
                          &c = vertices_[faces_[f + 2]];
    face_lo_.push_back(a.cwiseMin(b).cwiseMin(c));
    face_hi_.push_back(a.cwiseMax(b).cwiseMax(c));
  }
}

double MeshDistance::box_distance2(const Eigen::Vector3d& p, std::size_t face) const {
  const Eigen::Vector3d d =
      (face_lo_[face] - p).cwiseMax(p - face_hi_[face]).cwiseMax(Eigen::Vector3d::Zero());
  return d.squaredNorm();
}

// Ericson, Real-Time Collision Detection, 5.1.5: by the Voronoi region of p.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (denom == 0) return a;  // degenerate triangle: a is as good as any of its points
  return a + ab * (vb / denom) + ac * (vc / denom);
}

double MeshDistance::unsigned_distance(const Eigen::Vector3d& p, Eigen::Vector3d* closest) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < faces_.size(); f += 3) {
    if (box_distance2(p, f / 3) >= best) continue;  // no point of the triangle is nearer
    const Eigen::Vector3d q = closest_point_on_triangle(
        p, vertices_[faces_[f]], vertices_[faces_[f + 1]], vertices_[faces_[f + 2]]);
    const double d = (q - p).squaredNorm();
    if (d < best) {
      best = d;
      if (closest) *closest = q;
    }
  }
  return std::sqrt(best);
}

// Sum of the signed solid angles of the triangles seen from p (Van Oosterom and Strackee), / 4 pi.
double MeshDistance::winding_number(const Eigen::Vector3d& p) const {
  double total = 0;
  for (std::size_t f = 0; f < faces_.size(); f += 3) {
    const Eigen::Vector3d a = vertices_[faces_[f]] - p, b = vertices_[faces_[f + 1]] - p,
                          c = vertices_[faces_[f + 2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double div = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(det, div);
  }
  return total / (4 * std::numbers::pi);
}

bool MeshDistance::inside(const Eigen::Vector3d& p) const {
  if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
  return winding_number(p) > 0.5;
}

double MeshDistance::signed_distance(const Eigen::Vector3d& p) const {
  const double d = unsigned_distance(p);
  return inside(p) ? -d : d;
}

bool MeshDistance::within(const Eigen::Vector3d& p, double threshold) const {
  return near_surface(p, threshold) || inside(p);
}

bool MeshDistance::near_surface(const Eigen::Vector3d& p, double threshold) const {
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(threshold);
  if (((p - margin).array() > hi_.array()).any() || ((p + margin).array() < lo_.array()).any())
    return false;
  const double t2 = threshold * threshold;
  for (std::size_t f = 0; f < faces_.size(); f += 3) {
    if (box_distance2(p, f / 3) > t2) continue;
    const Eigen::Vector3d q = closest_point_on_triangle(
        p, vertices_[faces_[f]], vertices_[faces_[f + 1]], vertices_[faces_[f + 2]]);
    if ((q - p).squaredNorm() <= t2) return true;
  }
  return false;
}

}  // namespace copvk
