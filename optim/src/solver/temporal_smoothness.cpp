#include "copvk/optim/solver/temporal_smoothness.h"

#include "copvk/engine/error.h"

namespace copvk {
namespace {

struct Affine {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

Affine camera_pose(const Eigen::Isometry3d& camera_from_frame, const std::array<float, 16>& m) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = m[r * 4 + c];
    t(r) = m[r * 4 + 3];
  }
  return {camera_from_frame.linear() * R,
          camera_from_frame.linear() * t + camera_from_frame.translation()};
}

}  // namespace

VertexMoments vertex_moments(std::span<const float> vertices) {
  VertexMoments out;
  const std::size_t n = vertices.size() / 3;
  if (n == 0) return out;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    out.mean += v;
    out.second += v * v.transpose();
  }
  out.mean /= double(n);
  out.second /= double(n);
  return out;
}

double add_temporal_smoothness(const TemporalSmoothness& S,
                               std::span<const std::array<float, 16>> poses, double s,
                               std::span<PoseGradient> grad) {
  const std::size_t T = poses.size();
  if (S.camera_from_frame.size() != T || grad.size() != T)
    fail_input("temporal smoothness: " + std::to_string(T) + " poses for " +
               std::to_string(S.camera_from_frame.size()) + " cameras and " +
               std::to_string(grad.size()) + " gradients");
  if (S.weight == 0 || T < 2) return 0;
  const Eigen::Matrix3d& M = S.moments.second;
  const Eigen::Vector3d& m = S.moments.mean;
  double energy = 0;
  Affine previous = camera_pose(S.camera_from_frame[0], poses[0]);
  for (std::size_t t = 1; t < T; ++t) {
    const Affine next = camera_pose(S.camera_from_frame[t], poses[t]);
    const Eigen::Matrix3d D = next.R - previous.R;
    const Eigen::Vector3d d = next.t - previous.t;
    const Eigen::Vector3d Dm = D * m;
    energy += s * s * (D * M * D.transpose()).trace() + 2 * s * d.dot(Dm) + d.squaredNorm();
    // d/dD, d/dd and d/ds of this pair's term, weighted, then into each frame's pose through
    // its camera: R_camera = C R, t_camera = C t + c.
    const Eigen::Matrix3d gD = S.weight * (2 * s * s * D * M + 2 * s * d * m.transpose());
    const Eigen::Vector3d gd = S.weight * (2 * s * Dm + 2 * d);
    const Eigen::Matrix3d& Cn = S.camera_from_frame[t].linear();
    const Eigen::Matrix3d& Cp = S.camera_from_frame[t - 1].linear();
    grad[t].rotation += Cn.transpose() * gD;
    grad[t].translation += Cn.transpose() * gd;
    grad[t - 1].rotation -= Cp.transpose() * gD;
    grad[t - 1].translation -= Cp.transpose() * gd;
    grad[t].scale += S.weight * (2 * s * (D * M * D.transpose()).trace() + 2 * d.dot(Dm));
    previous = next;
  }
  return S.weight * energy;
}

}  // namespace copvk
