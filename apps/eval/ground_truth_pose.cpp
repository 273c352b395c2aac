#include "eval/ground_truth_pose.h"

#include "cop/eigen_pose.h"
#include "copvk/optim/metrics/pose_metrics.h"

namespace copvk::eval {

std::optional<Eigen::Isometry3d> ground_truth_camera_from_object(const hit::Bundle& b,
                                                                 std::size_t i) {
  if (!b.ground_truth || b.ground_truth->T_world_from_object.empty()) return std::nullopt;
  const auto& world_object = b.ground_truth->T_world_from_object[i];
  if (!world_object) return std::nullopt;
  const auto& gt_cameras = b.ground_truth->T_world_from_camera;
  const auto& camera =
      !gt_cameras.empty() && gt_cameras[i] ? gt_cameras[i] : b.frames[i].T_world_from_camera;
  const Eigen::Isometry3d world_from_camera =
      camera ? cop::isometry(*camera) : Eigen::Isometry3d::Identity();
  return world_from_camera.inverse() * cop::isometry(*world_object);
}

std::optional<double> mean_add_m(const hit::Bundle& bundle, const EvalObject& object,
                                 std::span<const std::size_t> frames,
                                 std::span<const Eigen::Isometry3d> T_camera_from_object,
                                 double scale) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t j = 0; j < frames.size(); ++j) {
    const auto gt = ground_truth_camera_from_object(bundle, frames[j]);
    if (!gt) continue;
    sum += pose_error(*gt, T_camera_from_object[j], scale, object.points, object.symmetries).add;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / double(n);
}

}  // namespace copvk::eval
