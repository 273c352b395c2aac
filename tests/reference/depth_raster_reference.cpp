#include "reference/depth_raster_reference.h"

#include <array>
#include <cmath>

namespace copvk::reference {
namespace {

using Point = std::array<double, 2>;

double edge(const Point& a, const Point& b, double px, double py) {
  return (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
}

}  // namespace

double triangle_depth_at(const std::vector<float>& vertices,
                         const std::vector<std::uint32_t>& faces, std::size_t f, int x, int y,
                         const DepthCamera& c) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::array<double, 3> z{};
  std::array<Point, 3> s{};
  for (int i = 0; i < 3; ++i) {
    const float* v = &vertices[3 * faces[3 * f + i]];
    z[i] = v[2];
    if (!(z[i] >= c.near_z)) return kNone;
    s[i] = {c.fx * v[0] / v[2] + c.cx, c.fy * v[1] / v[2] + c.cy};
  }
  const double area = edge(s[0], s[1], s[2][0], s[2][1]);
  if (area == 0) return kNone;
  const double orient = area > 0 ? 1 : -1, px = x + 0.5, py = y + 0.5;
  const double w0 = orient * edge(s[1], s[2], px, py), w1 = orient * edge(s[2], s[0], px, py),
               w2 = orient * edge(s[0], s[1], px, py);
  if (w0 < 0 || w1 < 0 || w2 < 0) return kNone;
  return (w0 + w1 + w2) / (w0 / z[0] + w1 / z[1] + w2 / z[2]);
}

DepthRaster depth_raster(const std::vector<float>& vertices,
                         const std::vector<std::uint32_t>& faces, const DepthCamera& c) {
  const std::size_t pixels = std::size_t(c.width) * c.height;
  DepthRaster out{std::vector<std::uint32_t>(pixels, UINT32_MAX),
                  std::vector<double>(pixels, std::numeric_limits<double>::infinity())};
  for (std::size_t f = 0; f < faces.size() / 3; ++f)
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const double d = triangle_depth_at(vertices, faces, f, x, y, c);
        const std::size_t i = std::size_t(y) * c.width + x;
        if (d < out.depth[i]) {
          out.depth[i] = d;
          out.face[i] = static_cast<std::uint32_t>(f);
        }
      }
  return out;
}

}  // namespace copvk::reference
