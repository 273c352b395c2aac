#include "copvk/optim/geometry/resting_poses.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace copvk {
namespace {

constexpr std::size_t kNeighbours = 8;

Eigen::Vector3d vertex(std::span<const float> v, std::size_t i) {
  return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}

std::vector<Eigen::Vector3d> fibonacci_sphere(std::size_t n) {
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - (2 * double(i) + 1) / double(n), r = std::sqrt(1 - z * z);
    out[i] = {r * std::cos(golden * double(i)), r * std::sin(golden * double(i)), z};
  }
  return out;
}

double support(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& g) {
  double h = -1e300;
  for (const auto& p : points) h = std::max(h, p.dot(g));
  return h;
}

// Each direction's nearest neighbours on the sphere, made symmetric. On a Fibonacci sphere a
// point's nearest neighbours lie at index offsets that are Fibonacci numbers, so only those are
// compared (n x 2 x 26, not n^2).
std::vector<std::vector<std::size_t>> neighbour_graph(const std::vector<Eigen::Vector3d>& g) {
  const std::size_t n = g.size();
  std::vector<std::size_t> offsets{1, 2};
  while (offsets.back() < n) offsets.push_back(offsets.back() + offsets[offsets.size() - 2]);
  std::vector<std::vector<std::size_t>> out(n);
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    for (std::size_t d : offsets) {
      if (i + d < n) near.emplace_back(-g[i].dot(g[i + d]), i + d);
      if (d <= i) near.emplace_back(-g[i].dot(g[i - d]), i - d);
    }
    const std::size_t k = std::min(kNeighbours, near.size());
    std::partial_sort(near.begin(), near.begin() + long(k), near.end());
    for (std::size_t m = 0; m < k; ++m) {
      out[i].push_back(near[m].second);
      out[near[m].second].push_back(i);
    }
  }
  for (auto& list : out) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return out;
}

// Directions within `radius` radians of g: a Fibonacci spiral over the cap.
std::vector<Eigen::Vector3d> cap(const Eigen::Vector3d& g, double radius, std::size_t n) {
  const Eigen::Vector3d u = g.unitOrthogonal(), w = g.cross(u);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0)), lowest = std::cos(radius);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - (1 - lowest) * (double(i) + 0.5) / double(n), r = std::sqrt(1 - z * z);
    const double a = golden * double(i);
    out.push_back(z * g + r * std::cos(a) * u + r * std::sin(a) * w);
  }
  return out;
}

// The normal of the hull face a sampled minimum at g stands on: the plane through the vertices
// that support some direction near g, where they are coplanar and that plane supports the whole
// mesh (a box's corners, a cap's rim); g itself otherwise (a rounded bottom touches the plane
// at a point, a bevelled one along several faces).
Eigen::Vector3d refined_down(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& g,
                             double spacing, double radius) {
  const double tolerance = 1e-5 * radius;
  std::vector<std::size_t> face;
  for (const Eigen::Vector3d& d : cap(g, 2.5 * spacing, 256)) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < points.size(); ++i)
      if (points[i].dot(d) > points[best].dot(d)) best = i;
    face.push_back(best);
  }
  std::sort(face.begin(), face.end());
  face.erase(std::unique(face.begin(), face.end()), face.end());
  if (face.size() < 3) return g;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : face) mean += points[i];
  mean /= double(face.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : face) cov += (points[i] - mean) * (points[i] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(g) < 0) n = -n;
  if (!(eig.eigenvalues()[1] > 0)) return g;  // collinear: an edge, not a face
  for (std::size_t i : face)
    if (std::abs((points[i] - mean).dot(n)) > tolerance) return g;  // not one plane
  if (support(points, n) > mean.dot(n) + tolerance) return g;       // not a supporting plane
  if (std::acos(std::clamp(n.dot(g), -1.0, 1.0)) > 2.5 * spacing) return g;
  return n;
}

struct Components {
  std::vector<std::size_t> parent;
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
};

}  // namespace

Eigen::Vector3d centre_of_mass(std::span<const float> vertices,
                               std::span<const std::uint32_t> faces) {
  const std::size_t n = vertices.size() / 3;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    origin += vertex(vertices, i);
    lo = lo.cwiseMin(vertex(vertices, i));
    hi = hi.cwiseMax(vertex(vertices, i));
  }
  if (n == 0) return origin;
  origin /= double(n);
  double volume = 0, area = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(), area_moment = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f + 2 < faces.size(); f += 3) {
    const Eigen::Vector3d a = vertex(vertices, faces[f]), b = vertex(vertices, faces[f + 1]),
                          c = vertex(vertices, faces[f + 2]);
    const double v = (a - origin).dot((b - origin).cross(c - origin)) / 6;
    volume += v;
    moment += v * (origin + a + b + c) / 4;
    const double s = (b - a).cross(c - a).norm() / 2;
    area += s;
    area_moment += s * (a + b + c) / 3;
  }
  const Eigen::Vector3d extent = hi - lo;
  if (std::abs(volume) > 1e-3 * extent.prod()) return moment / volume;
  return area > 0 ? Eigen::Vector3d(area_moment / area) : origin;
}

std::vector<RestingPose> resting_poses(std::span<const float> vertices,
                                       std::span<const std::uint32_t> faces, std::size_t directions,
                                       double merge_ridge) {
  const Eigen::Vector3d com = centre_of_mass(vertices, faces);
  std::vector<Eigen::Vector3d> points(vertices.size() / 3);
  double radius = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = vertex(vertices, i) - com;
    radius = std::max(radius, points[i].norm());
  }
  if (points.empty() || directions < 2 || radius == 0) return {};
  const std::vector<Eigen::Vector3d> g = fibonacci_sphere(directions);
  const double spacing = std::sqrt(4 * std::numbers::pi / double(directions));
  std::vector<double> h(directions);
  for (std::size_t i = 0; i < directions; ++i) h[i] = support(points, g[i]);
  const auto graph = neighbour_graph(g);
  const auto lower = [&](std::size_t a, std::size_t b) {
    return h[a] < h[b] || (h[a] == h[b] && a < b);
  };

  // Steepest descent over the graph: every direction rolls to a local minimum.
  std::vector<std::size_t> step(directions);
  for (std::size_t i = 0; i < directions; ++i) {
    step[i] = i;
    for (std::size_t j : graph[i])
      if (lower(j, step[i])) step[i] = j;
  }
  std::vector<std::size_t> basin(directions);
  for (std::size_t i = 0; i < directions; ++i) {
    std::size_t m = i;
    while (step[m] != m) m = step[m];
    basin[i] = m;
  }

  // Minima joined over low ridges, lowest ridges first; the higher minimum joins the lower.
  std::vector<std::tuple<double, std::size_t, std::size_t>> ridges;
  for (std::size_t i = 0; i < directions; ++i)
    for (std::size_t j : graph[i])
      if (j > i && basin[i] != basin[j]) ridges.emplace_back(std::max(h[i], h[j]), i, j);
  std::sort(ridges.begin(), ridges.end());
  Components parts{std::vector<std::size_t>(directions)};
  std::iota(parts.parent.begin(), parts.parent.end(), 0);
  // How far each minimum's centre of mass must rise to tip it out: the lowest ridge to any
  // other minimum's basin (the lowest minimum never tips out).
  std::vector<double> depth(directions, std::numeric_limits<double>::infinity());
  std::vector<bool> met(directions, false);
  for (const auto& [ridge, i, j] : ridges) {
    std::size_t a = parts.find(basin[i]), b = parts.find(basin[j]);
    if (a == b) continue;
    if (lower(a, b)) std::swap(a, b);  // a: the higher minimum
    if (!met[a]) {
      met[a] = true;
      depth[a] = ridge - h[a];
    }
    if (depth[a] < merge_ridge * radius) parts.parent[a] = b;
  }

  std::vector<std::size_t> mass(directions, 0);
  for (std::size_t i = 0; i < directions; ++i) ++mass[parts.find(basin[i])];
  std::vector<RestingPose> out;
  for (std::size_t m = 0; m < directions; ++m) {
    if (mass[m] == 0) continue;
    RestingPose p;
    p.down = refined_down(points, g[m], spacing, radius);
    p.height = support(points, p.down);
    p.probability = double(mass[m]) / double(directions);
    p.stability = depth[m] / h[m];
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const RestingPose& a, const RestingPose& b) {
    return a.stability > b.stability || (a.stability == b.stability && a.height < b.height);
  });
  return out;
}

}  // namespace copvk
