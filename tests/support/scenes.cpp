#include "support/scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace copvk::test {

Mesh icosphere(int levels, float radius) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<std::array<float, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                         {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                         {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2});
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (auto& tri : f) {
      std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                    c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  Mesh m;
  for (auto& p : v) {
    float n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (float c : p) m.vertices.push_back(radius * c / n);
  }
  for (auto& tri : f) m.faces.insert(m.faces.end(), tri.begin(), tri.end());
  return m;
}

Mesh two_boxes() {
  Mesh m;
  auto box = [&](float x0, float y0, float z0, float x1, float y1, float z1) {
    std::uint32_t base = static_cast<std::uint32_t>(m.vertex_count());
    for (int i = 0; i < 8; ++i) {
      m.vertices.push_back(i & 1 ? x1 : x0);
      m.vertices.push_back(i & 2 ? y1 : y0);
      m.vertices.push_back(i & 4 ? z1 : z0);
    }
    const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (auto& q : quads) {
      for (std::uint32_t i : {q[0], q[1], q[2], q[0], q[2], q[3]}) m.faces.push_back(base + i);
    }
  };
  box(-0.5f, -0.6f, -0.4f, 0.3f, 0.6f, 0.4f);
  box(0.3f, -0.3f, -0.1f, 0.8f, 0.2f, 0.1f);
  return m;
}

Mesh wedge_pile(int count, float radius, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(0, 2 * float(M_PI)), r(0.5f * radius, radius);
  Mesh m;
  m.vertices = {0, 0, 0};
  for (int i = 0; i < count; ++i) {
    const float a = angle(rng);
    for (float t : {a, a + 1.0f}) {
      const float rad = r(rng);
      m.vertices.insert(m.vertices.end(), {rad * std::cos(t), rad * std::sin(t), 0.0f});
    }
    m.faces.insert(m.faces.end(), {0u, 1u + 2u * i, 2u + 2u * i});
  }
  return m;
}

Mesh triangle_soup(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  Mesh m;
  for (int i = 0; i < count; ++i) {
    float cx = u(rng), cy = u(rng), cz = u(rng);
    float size = i % 7 == 0 ? 0.02f : 0.35f;
    for (int c = 0; c < 3; ++c) {
      m.vertices.push_back(cx + size * u(rng));
      m.vertices.push_back(cy + size * u(rng));
      m.vertices.push_back(cz + size * u(rng));
      m.faces.push_back(static_cast<std::uint32_t>(3 * i + c));
    }
  }
  return m;
}

View random_view(std::mt19937& rng, float distance, float focal, int width, int height) {
  std::normal_distribution<float> n(0, 1);
  std::uniform_real_distribution<float> u(-1, 1);
  // Random rotation from a normalised quaternion.
  float q[4] = {n(rng), n(rng), n(rng), n(rng)};
  float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (float& c : q) c /= len;
  const float w = q[0], x = q[1], y = q[2], z = q[3];
  const float R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                      2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                      2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  View v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.T_camera_from_object[4 * r + c] = R[3 * r + c];
  v.T_camera_from_object[3] = 0.05f * distance * u(rng);
  v.T_camera_from_object[7] = 0.05f * distance * u(rng);
  v.T_camera_from_object[11] = distance * (1 + 0.1f * u(rng));
  v.T_camera_from_object[15] = 1;
  v.scale = 1.0f + 0.2f * u(rng);
  v.K = {focal * (1 + 0.05f * u(rng)), focal * (1 + 0.05f * u(rng)), width / 2.0f + 2 * u(rng),
         height / 2.0f + 2 * u(rng)};
  return v;
}

reference::Scene reference_scene(const Mesh& mesh, const View& view, int width, int height,
                                 double sigma) {
  reference::Scene s;
  s.vertices_camera = reference::pose_vertices(mesh.vertices, view);
  s.faces = mesh.faces;
  s.K = view.K;
  s.width = width;
  s.height = height;
  s.sigma = sigma;
  return s;
}

std::vector<std::uint8_t> labels_from(const std::vector<double>& silhouette, int width, int height,
                                      std::mt19937& rng) {
  std::vector<std::uint8_t> labels(silhouette.size());
  std::uniform_int_distribution<int> shift(-3, 3);
  const int dx = shift(rng), dy = shift(rng);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int sx = std::clamp(x + dx, 0, width - 1), sy = std::clamp(y + dy, 0, height - 1);
      labels[std::size_t(y) * width + x] = silhouette[std::size_t(sy) * width + sx] > 0.5 ? 1 : 0;
    }
  // An occluder band: ignored pixels, as a hand would be.
  for (int y = height / 3; y < height / 3 + height / 6; ++y)
    for (int x = 0; x < width; ++x) labels[std::size_t(y) * width + x] = 2;
  return labels;
}

}  // namespace copvk::test
