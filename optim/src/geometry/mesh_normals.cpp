#include "copvk/optim/geometry/mesh_normals.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace copvk {

std::vector<float> angle_weighted_normals(std::span<const float> vertices,
                                          std::span<const std::uint32_t> faces) {
  const std::size_t n = vertices.size() / 3;
  std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
  auto at = [&](std::uint32_t i) {
    return Eigen::Vector3d(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
  };
  for (std::size_t f = 0; f + 2 < faces.size(); f += 3) {
    const std::uint32_t idx[3] = {faces[f], faces[f + 1], faces[f + 2]};
    const Eigen::Vector3d p[3] = {at(idx[0]), at(idx[1]), at(idx[2])};
    const Eigen::Vector3d normal = (p[1] - p[0]).cross(p[2] - p[0]);
    if (normal.norm() == 0) continue;
    const Eigen::Vector3d unit = normal.normalized();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
      sum[idx[c]] += angle * unit;
    }
  }
  std::vector<float> out(3 * n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const double len = sum[i].norm();
    if (len == 0) continue;
    for (int c = 0; c < 3; ++c) out[3 * i + c] = float(sum[i][c] / len);
  }
  return out;
}

}  // namespace copvk
