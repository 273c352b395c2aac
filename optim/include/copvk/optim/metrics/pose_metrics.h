#pragma once
// Object pose metrics of docs/method.md ("Metrics"): ADD and its symmetry-aware form, rotation
// and translation errors, the object's diameter, and the occlusion-aware mask IoU.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace copvk {

// A continuous symmetry as BOP's models_info.json states it: rotations by any angle about
// `axis` through `offset` (object frame).
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), offset = Eigen::Vector3d::Zero();
};

// The symmetry transforms S of an object (T_gt S is as correct as T_gt), BOP's construction:
// the identity and each discrete transform, each composed with `continuous_steps` rotations
// evenly spaced over 360 degrees about every continuous axis (the identity among them). 360
// steps leave a vertex at distance r from the axis at most r sin(0.5 deg) = 0.0087 r from an
// exact symmetric pose. Throws copvk::Error for a zero axis or fewer than 1 step.
std::vector<Eigen::Isometry3d> symmetry_transforms(std::span<const Eigen::Isometry3d> discrete,
                                                   std::span<const ContinuousSymmetry> continuous,
                                                   int continuous_steps = 360);

// The largest distance between two of the points; 0 for fewer than two.
double diameter(std::span<const Eigen::Vector3d> points);

struct PoseError {
  double add = 0;            // mean distance, the points' units
  std::size_t symmetry = 0;  // the transform of `symmetries` that gave `add`
  double rotation_deg = 0;   // angle of R_pred^T R_gt R_S
  double translation = 0;    // |t(T_gt S) - t_pred|: where the object origin should be
};

// ADD of a predicted pose T_pred (applied to scale * v) against T_gt, minimised over
// `symmetries` (non-empty; {identity} for plain ADD): mean over `points` of
// |T_gt S v - T_pred (scale v)|, and the rotation and translation errors of that S.
PoseError pose_error(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_pred, double scale,
                     std::span<const Eigen::Vector3d> points,
                     std::span<const Eigen::Isometry3d> symmetries);

// The IoU of one crop (docs/method.md, "Metrics"): |keep S^ n ref| / |keep S^ u ref| with
// S^ = silhouette > 0.5, `labels` values of copvk::Label (engine/silhouette_renderer.h). None
// when the union is empty.
std::optional<double> occlusion_aware_iou(std::span<const float> silhouette,
                                          std::span<const std::uint8_t> labels);

}  // namespace copvk
