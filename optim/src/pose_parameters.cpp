#include "copvk/optim/pose_parameters.h"

#include <cmath>

#include "copvk/engine/error.h"
#include "copvk/optim/rotation_6d.h"
#include "copvk/optim/row_major.h"

namespace copvk {
namespace {

constexpr Eigen::Index kPerPose = 9;

}  // namespace

PoseParameters::PoseParameters(PoseLayout layout, std::uint32_t frames,
                               const Eigen::Isometry3d& initial, double scale, bool optimise_scale)
    : layout_(layout), frames_(frames), optimise_scale_(optimise_scale), fixed_scale_(scale) {
  if (frames == 0) fail_input("pose parameters: a segment needs at least one frame");
  if (!(std::isfinite(scale) && scale > 0))
    fail_input("pose parameters: the scale must be positive and finite");
  values_.resize(kPerPose * poses() + (optimise_scale ? 1 : 0));
  for (std::uint32_t p = 0; p < poses(); ++p) set_pose(p, initial);
  if (optimise_scale) values_[values_.size() - 1] = scale;
}

PoseParameters::PoseParameters(std::uint32_t frames, std::span<const Eigen::Isometry3d> initial,
                               double scale, bool optimise_scale)
    : PoseParameters(PoseLayout::PerFrame, frames, Eigen::Isometry3d::Identity(), scale,
                     optimise_scale) {
  if (initial.size() != frames)
    fail_input("pose parameters: " + std::to_string(initial.size()) +
               " initial poses; expected one per frame, " + std::to_string(frames));
  for (std::uint32_t t = 0; t < frames; ++t) set_pose(t, initial[t]);
}

void PoseParameters::set_pose(std::uint32_t p, const Eigen::Isometry3d& T) {
  values_.segment<6>(kPerPose * p) = rotation_to_6d(T.linear());
  values_.segment<3>(kPerPose * p + 6) = T.translation();
}

Eigen::Isometry3d PoseParameters::pose(std::uint32_t frame) const {
  const Eigen::Index p = layout_ == PoseLayout::Shared ? 0 : Eigen::Index(frame);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_6d(values_.segment<6>(kPerPose * p));
  T.translation() = values_.segment<3>(kPerPose * p + 6);
  return T;
}

double PoseParameters::scale() const {
  return optimise_scale_ ? values_[values_.size() - 1] : fixed_scale_;
}

std::vector<std::array<float, 16>> PoseParameters::matrices() const {
  std::vector<std::array<float, 16>> out(frames_);
  for (std::uint32_t t = 0; t < frames_; ++t) out[t] = row_major(pose(t));
  return out;
}

bool PoseParameters::valid() const {
  if (!values_.allFinite() || !(scale() > 0)) return false;
  for (std::uint32_t p = 0; p < poses(); ++p) {
    const Eigen::Vector3d a1 = values_.segment<3>(kPerPose * p),
                          a2 = values_.segment<3>(kPerPose * p + 3);
    if (a1.norm() < 1e-9 || a1.normalized().cross(a2).norm() < 1e-9) return false;
  }
  return true;
}

Eigen::VectorXd PoseParameters::gradient(std::span<const PoseGradient> per_frame) const {
  if (per_frame.size() != frames_)
    fail_input("pose parameters: " + std::to_string(per_frame.size()) +
               " pose gradients; expected one per frame, " + std::to_string(frames_));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(values_.size());
  for (std::uint32_t t = 0; t < frames_; ++t) {
    const Eigen::Index p = layout_ == PoseLayout::Shared ? 0 : Eigen::Index(t);
    const Rotation6d a = values_.segment<6>(kPerPose * p);
    g.segment<6>(kPerPose * p) += rotation_6d_gradient(a, per_frame[t].rotation);
    g.segment<3>(kPerPose * p + 6) += per_frame[t].translation;
    if (optimise_scale_) g[g.size() - 1] += per_frame[t].scale;
  }
  return g;
}

}  // namespace copvk
