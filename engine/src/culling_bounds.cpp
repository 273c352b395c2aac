#include "culling_bounds.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace copvk {
namespace {

// A sphere around points[i] for i in `indices` (3 floats per point), radius rounded up by a
// relative margin far above float rounding of the distances the shaders compare it with.
std::array<float, 4> sphere(std::span<const float> points, std::span<const std::uint32_t> indices) {
  if (indices.empty()) return {0, 0, 0, -1};
  std::array<double, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::max());
  hi.fill(std::numeric_limits<double>::lowest());
  for (std::uint32_t i : indices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(points[3 * i + a]));
      hi[a] = std::max(hi[a], double(points[3 * i + a]));
    }
  const std::array<double, 3> c{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  double r2 = 0;
  for (std::uint32_t i : indices) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (points[3 * i + a] - c[a]) * (points[3 * i + a] - c[a]);
    r2 = std::max(r2, d2);
  }
  const double extent = std::max({std::abs(lo[0]), std::abs(lo[1]), std::abs(lo[2]),
                                  std::abs(hi[0]), std::abs(hi[1]), std::abs(hi[2])});
  const double r = std::sqrt(r2) * (1 + 1e-4) + extent * 1e-5;
  return {float(c[0]), float(c[1]), float(c[2]), std::nextafter(float(r), 3e38f)};
}

// Interleaves the bits of a 10-bit cell coordinate per axis.
std::uint32_t morton(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint32_t code = 0;
  for (int b = 0; b < 10; ++b)
    code |= ((x >> b) & 1u) << (3 * b) | ((y >> b) & 1u) << (3 * b + 1) |
            ((z >> b) & 1u) << (3 * b + 2);
  return code;
}

}  // namespace

VertexClusters cluster_vertices(std::span<const float> vertices, std::uint32_t cluster_size) {
  const std::uint32_t n = static_cast<std::uint32_t>(vertices.size() / 3);
  std::array<float, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<float>::max());
  hi.fill(std::numeric_limits<float>::lowest());
  for (std::uint32_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], vertices[3 * v + a]);
      hi[a] = std::max(hi[a], vertices[3 * v + a]);
    }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(n);
  for (std::uint32_t v = 0; v < n; ++v) {
    std::array<std::uint32_t, 3> cell{};
    for (int a = 0; a < 3; ++a) {
      const float span = hi[a] - lo[a];
      const float u = span > 0 ? (vertices[3 * v + a] - lo[a]) / span : 0.0f;
      cell[a] = std::min<std::uint32_t>(1023, static_cast<std::uint32_t>(u * 1024));
    }
    keyed[v] = {morton(cell[0], cell[1], cell[2]), v};
  }
  std::sort(keyed.begin(), keyed.end());
  VertexClusters out;
  out.offsets.push_back(0);
  for (std::uint32_t first = 0; first < n; first += cluster_size) {
    const std::uint32_t last = std::min(n, first + cluster_size);
    std::vector<std::uint32_t> members;
    for (std::uint32_t i = first; i < last; ++i) members.push_back(keyed[i].second);
    std::sort(members.begin(), members.end());
    const auto s = sphere(vertices, members);
    out.order.insert(out.order.end(), members.begin(), members.end());
    out.offsets.push_back(last);
    out.spheres.insert(out.spheres.end(), s.begin(), s.end());
  }
  return out;
}

}  // namespace copvk
