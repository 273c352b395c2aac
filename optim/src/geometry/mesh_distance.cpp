#include "copvk/optim/geometry/mesh_distance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "copvk/engine/error.h"

namespace copvk {
namespace {

constexpr std::uint32_t kLeafTriangles = 8;

// Squared distance from p to the box [lo, hi]: a lower bound on the distance to what it holds.
double box_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(Eigen::Vector3d::Zero()).squaredNorm();
}

// Nodes still to visit. Each visit replaces a node by at most its two children, and the median
// split halves the triangles per level, so 2 + log2(triangles) entries always suffice.
class NodeStack {
 public:
  void push(std::uint32_t node) { nodes_[size_++] = node; }
  std::uint32_t pop() { return nodes_[--size_]; }
  bool empty() const { return size_ == 0; }

 private:
  std::array<std::uint32_t, 66> nodes_{};
  std::size_t size_ = 0;
};

}  // namespace

MeshDistance::MeshDistance(std::span<const double> vertices, std::span<const std::uint32_t> faces)
    : faces_(faces.begin(), faces.end()) {
  if (vertices.size() % 3 != 0 || faces.size() % 3 != 0 || faces.empty())
    fail_input("mesh distance: expected xyz vertices and at least one triangle");
  for (std::size_t i = 0; i < vertices.size(); i += 3)
    vertices_.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
  for (std::uint32_t f : faces_)
    if (f >= vertices_.size()) fail_input("mesh distance: face index out of range");
  for (std::size_t f = 0; f < faces_.size(); f += 3) {
    const Eigen::Vector3d &a = vertices_[faces_[f]], &b = vertices_[faces_[f + 1]],
                          &c = vertices_[faces_[f + 2]];
    face_lo_.push_back(a.cwiseMin(b).cwiseMin(c));
    face_hi_.push_back(a.cwiseMax(b).cwiseMax(c));
  }
  order_.resize(face_lo_.size());
  for (std::uint32_t f = 0; f < order_.size(); ++f) order_[f] = f;
  nodes_.resize(1);
  build(0, 0, static_cast<std::uint32_t>(order_.size()));
}

// Fills nodes_[node] for the triangles order_[begin, end): a leaf of at most kLeafTriangles, or
// two children split at the median of the triangles' box centres along the longest axis.
void MeshDistance::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
  Eigen::Vector3d lo = face_lo_[order_[begin]], hi = face_hi_[order_[begin]];
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(face_lo_[order_[i]]);
    hi = hi.cwiseMax(face_hi_[order_[i]]);
  }
  nodes_[node].lo = lo;
  nodes_[node].hi = hi;
  if (end - begin <= kLeafTriangles) {
    nodes_[node].first = begin;
    nodes_[node].count = end - begin;
    return;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return face_lo_[a][axis] + face_hi_[a][axis] <
                            face_lo_[b][axis] + face_hi_[b][axis];
                   });
  const auto children = static_cast<std::uint32_t>(nodes_.size());
  nodes_.resize(children + 2);
  nodes_[node].first = children;
  build(children, begin, mid);
  build(children + 1, mid, end);
}

Eigen::Vector3d MeshDistance::closest_on(const Eigen::Vector3d& p, std::uint32_t face) const {
  return closest_point_on_triangle(p, vertices_[faces_[3 * face]], vertices_[faces_[3 * face + 1]],
                                   vertices_[faces_[3 * face + 2]]);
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
  NodeStack stack;
  stack.push(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.pop()];
    if (box_distance2(p, node.lo, node.hi) >= best) continue;  // no point in it is nearer
    if (node.count == 0) {
      // The nearer child is searched first, so that the farther one is more often pruned.
      const std::uint32_t a = node.first, b = node.first + 1;
      const bool a_nearer = box_distance2(p, nodes_[a].lo, nodes_[a].hi) <=
                            box_distance2(p, nodes_[b].lo, nodes_[b].hi);
      stack.push(a_nearer ? b : a);
      stack.push(a_nearer ? a : b);
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const std::uint32_t f = order_[i];
      if (box_distance2(p, face_lo_[f], face_hi_[f]) >= best) continue;
      const Eigen::Vector3d q = closest_on(p, f);
      const double d = (q - p).squaredNorm();
      if (d < best) {
        best = d;
        if (closest) *closest = q;
      }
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
  const Node& root = nodes_[0];  // the box of every triangle
  if ((p.array() < root.lo.array()).any() || (p.array() > root.hi.array()).any()) return false;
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
  const double t2 = threshold * threshold;
  NodeStack stack;
  stack.push(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.pop()];
    if (box_distance2(p, node.lo, node.hi) > t2) continue;
    if (node.count == 0) {
      stack.push(node.first);
      stack.push(node.first + 1);
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const std::uint32_t f = order_[i];
      if (box_distance2(p, face_lo_[f], face_hi_[f]) <= t2 &&
          (closest_on(p, f) - p).squaredNorm() <= t2)
        return true;
    }
  }
  return false;
}

}  // namespace copvk
