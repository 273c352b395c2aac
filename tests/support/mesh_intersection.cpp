#include "support/mesh_intersection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace copvk::test {
namespace {

using Vec3 = Eigen::Vector3d;

bool same_strict_sign(const std::array<double, 3>& d) {
  return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
}

// Where the triangle crosses the other's plane, as an interval along the planes' common line:
// `p` are the vertices' projections on that line, `d` their signed distances to the plane.
std::array<double, 2> crossing_interval(const std::array<double, 3>& p,
                                        const std::array<double, 3>& d) {
  auto from_lone = [&](int lone, int a, int b) {
    const double ta = p[lone] + (p[a] - p[lone]) * d[lone] / (d[lone] - d[a]);
    const double tb = p[lone] + (p[b] - p[lone]) * d[lone] / (d[lone] - d[b]);
    return std::array<double, 2>{std::min(ta, tb), std::max(ta, tb)};
  };
  if (d[0] * d[1] > 0) return from_lone(2, 0, 1);
  if (d[0] * d[2] > 0) return from_lone(1, 0, 2);
  if (d[1] * d[2] > 0 || d[0] != 0) return from_lone(0, 1, 2);
  if (d[1] != 0) return from_lone(1, 0, 2);
  return from_lone(2, 0, 1);
}

double orient_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double o1 = orient_2d(a, b, c), o2 = orient_2d(a, b, d);
  const double o3 = orient_2d(c, d, a), o4 = orient_2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                       double o) {
    return o == 0 && r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) &&
           r.y() >= std::min(p.y(), q.y()) && r.y() <= std::max(p.y(), q.y());
  };
  return on_segment(a, b, c, o1) || on_segment(a, b, d, o2) || on_segment(c, d, a, o3) ||
         on_segment(c, d, b, o4);
}

bool inside_2d(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& p) {
  const double a = orient_2d(t[0], t[1], p), b = orient_2d(t[1], t[2], p),
               c = orient_2d(t[2], t[0], p);
  return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
}

bool coplanar_overlap(const Triangle& P, const Triangle& Q, const Vec3& n) {
  int drop = 0;
  n.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  std::array<Eigen::Vector2d, 3> p, q;
  for (int k = 0; k < 3; ++k) {
    p[k] = {P[k][u], P[k][v]};
    q[k] = {Q[k][u], Q[k][v]};
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (segments_meet(p[a], p[(a + 1) % 3], q[b], q[(b + 1) % 3])) return true;
  return inside_2d(p, q[0]) || inside_2d(q, p[0]);
}

bool share_vertex(std::span<const std::uint32_t> faces, std::size_t f, std::size_t g) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (faces[3 * f + a] == faces[3 * g + b]) return true;
  return false;
}

}  // namespace

Triangle triangle(std::span<const double> xyz, std::span<const std::uint32_t> faces,
                  std::size_t f) {
  const auto point = [&](std::uint32_t i) {
    return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  };
  return {point(faces[3 * f]), point(faces[3 * f + 1]), point(faces[3 * f + 2])};
}

bool triangles_intersect(const Triangle& P, const Triangle& Q) {
  const Vec3 np = (P[1] - P[0]).cross(P[2] - P[0]);
  std::array<double, 3> dq;
  for (int k = 0; k < 3; ++k) dq[k] = np.dot(Q[k] - P[0]);
  if (same_strict_sign(dq)) return false;
  const Vec3 nq = (Q[1] - Q[0]).cross(Q[2] - Q[0]);
  std::array<double, 3> dp;
  for (int k = 0; k < 3; ++k) dp[k] = nq.dot(P[k] - Q[0]);
  if (same_strict_sign(dp)) return false;
  if (dq[0] == 0 && dq[1] == 0 && dq[2] == 0) return coplanar_overlap(P, Q, np);
  const Vec3 line = np.cross(nq);
  std::array<double, 3> pp, pq;
  for (int k = 0; k < 3; ++k) {
    pp[k] = line.dot(P[k]);
    pq[k] = line.dot(Q[k]);
  }
  const auto a = crossing_interval(pp, dp), b = crossing_interval(pq, dq);
  return a[0] <= b[1] && b[0] <= a[1];
}

// Intersecting pairs among all pairs of faces that share no vertex. Pairs whose bounding boxes
// are apart cannot intersect; a sweep along x skips them, every other pair gets the exact test.
std::size_t self_intersections(const Surface& mesh) {
  const std::size_t F = mesh.faces.size() / 3;
  std::vector<Eigen::AlignedBox3d> box(F);
  for (std::size_t f = 0; f < F; ++f)
    for (const Vec3& p : triangle(mesh.vertices, mesh.faces, f)) box[f].extend(p);
  std::vector<std::size_t> order(F);
  for (std::size_t f = 0; f < F; ++f) order[f] = f;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return box[a].min().x() < box[b].min().x(); });
  std::size_t count = 0;
  for (std::size_t i = 0; i < F; ++i)
    for (std::size_t j = i + 1; j < F; ++j) {
      const std::size_t f = order[i], g = order[j];
      if (box[g].min().x() > box[f].max().x()) break;
      if (!box[f].intersects(box[g]) || share_vertex(mesh.faces, f, g)) continue;
      if (triangles_intersect(triangle(mesh.vertices, mesh.faces, f),
                              triangle(mesh.vertices, mesh.faces, g)))
        ++count;
    }
  return count;
}

// The generalised winding number of the mesh about p (1 inside, 0 outside), from the solid
// angles of its triangles (Van Oosterom and Strackee).
double winding_number(const Surface& mesh, const Vec3& p) {
  double solid = 0;
  for (std::size_t f = 0; f < mesh.faces.size() / 3; ++f) {
    Triangle t = triangle(mesh.vertices, mesh.faces, f);
    for (Vec3& v : t) v -= p;
    const double la = t[0].norm(), lb = t[1].norm(), lc = t[2].norm();
    const double numerator = t[0].dot(t[1].cross(t[2]));
    const double denominator =
        la * lb * lc + t[0].dot(t[1]) * lc + t[1].dot(t[2]) * la + t[2].dot(t[0]) * lb;
    solid += 2 * std::atan2(numerator, denominator);
  }
  return solid / (4 * std::numbers::pi);
}

}  // namespace copvk::test
