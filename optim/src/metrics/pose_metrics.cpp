#include "copvk/optim/metrics/pose_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "copvk/engine/error.h"
#include "copvk/engine/silhouette_renderer.h"

namespace copvk {

std::vector<Eigen::Isometry3d> symmetry_transforms(std::span<const Eigen::Isometry3d> discrete,
                                                   std::span<const ContinuousSymmetry> continuous,
                                                   int continuous_steps) {
  if (continuous_steps < 1) fail_input("symmetry_transforms: expected at least 1 step");
  std::vector<Eigen::Isometry3d> out{Eigen::Isometry3d::Identity()};
  out.insert(out.end(), discrete.begin(), discrete.end());
  for (const ContinuousSymmetry& c : continuous) {
    if (!(c.axis.norm() > 0)) fail_input("symmetry_transforms: a continuous axis is zero");
    const Eigen::Vector3d axis = c.axis.normalized();
    const std::vector<Eigen::Isometry3d> before = out;
    out.clear();
    for (int i = 0; i < continuous_steps; ++i) {
      const double angle = 2 * std::numbers::pi * i / continuous_steps;
      const Eigen::Isometry3d about_axis = Eigen::Translation3d(c.offset) *
                                           Eigen::AngleAxisd(angle, axis) *
                                           Eigen::Translation3d(-c.offset);
      for (const Eigen::Isometry3d& s : before) out.push_back(about_axis * s);
    }
  }
  return out;
}

double diameter(std::span<const Eigen::Vector3d> points) {
  double best = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      best = std::max(best, (points[i] - points[j]).squaredNorm());
  return std::sqrt(best);
}

PoseError pose_error(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_pred, double scale,
                     std::span<const Eigen::Vector3d> points,
                     std::span<const Eigen::Isometry3d> symmetries) {
  if (symmetries.empty()) fail_input("pose_error: expected at least the identity symmetry");
  if (points.empty()) fail_input("pose_error: expected points");
  std::vector<Eigen::Vector3d> predicted(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) predicted[i] = T_pred * (scale * points[i]);
  PoseError best;
  best.add = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < symmetries.size(); ++s) {
    const Eigen::Isometry3d truth = T_gt * symmetries[s];
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      sum += (truth * points[i] - predicted[i]).norm();
    const double add = sum / double(points.size());
    if (add < best.add) {
      best.add = add;
      best.symmetry = s;
    }
  }
  const Eigen::Isometry3d truth = T_gt * symmetries[best.symmetry];
  const Eigen::AngleAxisd difference(T_pred.linear().transpose() * truth.linear());
  best.rotation_deg = std::abs(difference.angle()) * 180 / std::numbers::pi;
  best.translation = (truth.translation() - T_pred.translation()).norm();
  return best;
}

std::optional<double> occlusion_aware_iou(std::span<const float> silhouette,
                                          std::span<const std::uint8_t> labels) {
  if (silhouette.size() != labels.size())
    fail_input("occlusion_aware_iou: " + std::to_string(silhouette.size()) +
               " silhouette pixels but " + std::to_string(labels.size()) + " labels");
  std::size_t intersection = 0, union_ = 0;
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const Label label = Label(labels[p]);
    if (label == Label::Ignored) continue;
    const bool predicted = silhouette[p] > 0.5f, object = label == Label::Object;
    intersection += predicted && object;
    union_ += predicted || object;
  }
  if (union_ == 0) return std::nullopt;
  return double(intersection) / double(union_);
}

}  // namespace copvk
