#include "bench_views.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace copvk::cli {

std::vector<View> crop_views(const std::vector<float>& vertices, std::uint32_t size,
                             std::size_t count, std::uint32_t seed) {
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], vertices[i]);
    hi[i % 3] = std::max(hi[i % 3], vertices[i]);
  }
  const float centre[3] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const float diameter = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const float focal = float(size);
  const float distance = focal * diameter / (float(size) / 1.8f);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 1);
  std::vector<View> views(count);
  for (View& v : views) {
    float q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const float w = q[0] / len, x = q[1] / len, y = q[2] / len, z = q[3] / len;
    const float R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                        2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                        2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    for (int r = 0; r < 3; ++r) {
      float t = r == 2 ? distance : 0.0f;
      for (int c = 0; c < 3; ++c) {
        v.T_camera_from_object[4 * r + c] = R[3 * r + c];
        t -= R[3 * r + c] * centre[c];  // rotate about the object's centre
      }
      v.T_camera_from_object[4 * r + 3] = t;
    }
    v.T_camera_from_object[15] = 1;
    v.K = {focal, focal, size / 2.0f, size / 2.0f};
  }
  return views;
}

}  // namespace copvk::cli
