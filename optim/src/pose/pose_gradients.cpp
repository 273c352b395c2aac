#include "copvk/optim/pose/pose_gradients.h"

#include <Eigen/Core>

namespace copvk {
namespace {

Eigen::Matrix3d rotation_of(const std::array<float, 16>& T) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = T[4 * i + j];
  return r;
}

}  // namespace

std::vector<PoseGradient> chain_to_poses(
    std::span<const float> object_vertices, std::span<const float> object_normals,
    std::span<const std::array<float, 16>> poses, std::span<const float> pose_scales,
    std::span<const float> grad_vertices,
    std::span<const GeometryResult::NormalGradient> grad_normals) {
  const std::size_t V = object_vertices.size() / 3;
  std::vector<PoseGradient> out(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Matrix3d R = rotation_of(poses[i]);
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();  // sum_v g_v v^T
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t v = 0; v < V; ++v) {
      const float* g = &grad_vertices[(i * V + v) * 3];
      const Eigen::Vector3d gv(g[0], g[1], g[2]);
      const Eigen::Vector3d p(object_vertices[3 * v], object_vertices[3 * v + 1],
                              object_vertices[3 * v + 2]);
      outer += gv * p.transpose();
      sum += gv;
    }
    out[i].rotation = double(pose_scales[i]) * outer;
    out[i].translation = sum;
    out[i].scale = (R.transpose() * outer).trace();  // sum_v g_v . (R v)
  }
  for (const auto& e : grad_normals) {
    const Eigen::Vector3d g(e.grad[0], e.grad[1], e.grad[2]);
    const Eigen::Vector3d n(object_normals[3 * e.vertex], object_normals[3 * e.vertex + 1],
                            object_normals[3 * e.vertex + 2]);
    out[e.pose].rotation += g * n.transpose();
  }
  return out;
}

void add_camera_gradients(const std::array<float, 16>& T_camera_from_frame,
                          std::span<const float> grad_camera, std::span<float> out) {
  const Eigen::Matrix3d A = rotation_of(T_camera_from_frame);
  for (std::size_t v = 0; v + 2 < grad_camera.size(); v += 3) {
    const Eigen::Vector3d g =
        A.transpose() * Eigen::Vector3d(grad_camera[v], grad_camera[v + 1], grad_camera[v + 2]);
    for (int c = 0; c < 3; ++c) out[v + c] += float(g[c]);
  }
}

}  // namespace copvk
