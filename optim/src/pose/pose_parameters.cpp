#include "copvk/optim/pose/pose_parameters.h"

#include <cmath>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/row_major.h"
#include "copvk/optim/pose/rotation_6d.h"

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
  for (std::uint32_t p = 0; p < poses(); ++p)
    set_pose(
        p, layout == PoseLayout::CorrectedHand && p > 0 ? Eigen::Isometry3d::Identity() : initial);
  if (optimise_scale) values_[values_.size() - 1] = scale;
}

PoseParameters::PoseParameters(PoseLayout layout, std::uint32_t frames,
                               std::span<const Eigen::Isometry3d> initial, double scale,
                               bool optimise_scale)
    : PoseParameters(layout, frames, Eigen::Isometry3d::Identity(), scale, optimise_scale) {
  if (layout == PoseLayout::Shared)
    fail_input("pose parameters: a shared pose cannot start from a pose per frame");
  if (initial.size() != frames)
    fail_input("pose parameters: " + std::to_string(initial.size()) +
               " initial poses; expected one per frame, " + std::to_string(frames));
  if (layout == PoseLayout::PerFrame) {
    for (std::uint32_t t = 0; t < frames; ++t) set_pose(t, initial[t]);
    return;
  }
  const Eigen::Isometry3d& shared = initial[frames / 2];
  set_pose(0, shared);
  for (std::uint32_t t = 0; t < frames; ++t) set_pose(1 + t, initial[t] * shared.inverse());
}

void PoseParameters::set_pose(std::uint32_t p, const Eigen::Isometry3d& T) {
  values_.segment<6>(kPerPose * p) = rotation_to_6d(T.linear());
  values_.segment<3>(kPerPose * p + 6) = T.translation();
}

Eigen::Isometry3d PoseParameters::block(std::uint32_t p) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_6d(values_.segment<6>(kPerPose * p));
  T.translation() = values_.segment<3>(kPerPose * p + 6);
  return T;
}

Eigen::Isometry3d PoseParameters::pose(std::uint32_t frame) const {
  switch (layout_) {
    case PoseLayout::Shared:
      return block(0);
    case PoseLayout::PerFrame:
      return block(frame);
    case PoseLayout::CorrectedHand:
      return block(1 + frame) * block(0);
  }
  return block(0);
}

Eigen::Isometry3d PoseParameters::geometry_pose(std::uint32_t frame) const {
  return layout_ == PoseLayout::CorrectedHand ? block(0) : pose(frame);
}

Eigen::Isometry3d PoseParameters::correction(std::uint32_t frame) const {
  return layout_ == PoseLayout::CorrectedHand ? block(1 + frame) : Eigen::Isometry3d::Identity();
}

double PoseParameters::scale() const {
  return optimise_scale_ ? values_[values_.size() - 1] : fixed_scale_;
}

std::vector<std::array<float, 16>> PoseParameters::matrices() const {
  std::vector<std::array<float, 16>> out(frames_);
  for (std::uint32_t t = 0; t < frames_; ++t) out[t] = row_major(pose(t));
  return out;
}

std::vector<std::array<float, 16>> PoseParameters::geometry_matrices() const {
  std::vector<std::array<float, 16>> out(frames_);
  for (std::uint32_t t = 0; t < frames_; ++t) out[t] = row_major(geometry_pose(t));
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

Eigen::VectorXd PoseParameters::gradient(std::span<const PoseGradient> per_frame,
                                         std::span<const PoseGradient> per_frame_geometry) const {
  if (per_frame.size() != frames_ ||
      !(per_frame_geometry.empty() || per_frame_geometry.size() == frames_))
    fail_input("pose parameters: " + std::to_string(per_frame.size()) + " and " +
               std::to_string(per_frame_geometry.size()) +
               " pose gradients; expected one per frame, " + std::to_string(frames_));
  // dE/dR and dE/dt of each block first, then through the 6D parameters.
  std::vector<Eigen::Matrix3d> dR(poses(), Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> dt(poses(), Eigen::Vector3d::Zero());
  double ds = 0;
  const Eigen::Isometry3d shared = block(0);
  for (std::uint32_t t = 0; t < frames_; ++t) {
    const PoseGradient& g = per_frame[t];
    ds += g.scale;
    if (layout_ != PoseLayout::CorrectedHand) {
      const std::uint32_t p = layout_ == PoseLayout::Shared ? 0 : t;
      dR[p] += g.rotation;
      dt[p] += g.translation;
      continue;
    }
    // Frame t's pose D S: R = R_D R_S, t = R_D t_S + t_D.
    const Eigen::Isometry3d D = block(1 + t);
    dR[1 + t] +=
        g.rotation * shared.linear().transpose() + g.translation * shared.translation().transpose();
    dt[1 + t] += g.translation;
    dR[0] += D.linear().transpose() * g.rotation;
    dt[0] += D.linear().transpose() * g.translation;
  }
  for (std::uint32_t t = 0; t < per_frame_geometry.size(); ++t) {
    const PoseGradient& g = per_frame_geometry[t];
    const std::uint32_t p = layout_ == PoseLayout::PerFrame ? t : 0;
    dR[p] += g.rotation;
    dt[p] += g.translation;
    ds += g.scale;
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(values_.size());
  for (std::uint32_t p = 0; p < poses(); ++p) {
    const Rotation6d a = values_.segment<6>(kPerPose * p);
    out.segment<6>(kPerPose * p) = rotation_6d_gradient(a, dR[p]);
    out.segment<3>(kPerPose * p + 6) = dt[p];
  }
  if (optimise_scale_) out[out.size() - 1] = ds;
  return out;
}

double PoseParameters::correction_prior(const HandCorrectionPrior& prior,
                                        Eigen::VectorXd& grad) const {
  if (layout_ != PoseLayout::CorrectedHand || prior.weight == 0) return 0;
  const double wt = prior.weight / (prior.sigma_m * prior.sigma_m),
               wr = prior.weight / (2 * prior.sigma_rad * prior.sigma_rad);
  double energy = 0;
  for (std::uint32_t t = 0; t < frames_; ++t) {
    const std::uint32_t p = 1 + t;
    const Eigen::Isometry3d D = block(p);
    const Eigen::Matrix3d off = D.linear() - Eigen::Matrix3d::Identity();
    energy += wt * D.translation().squaredNorm() + wr * off.squaredNorm();
    const Rotation6d a = values_.segment<6>(kPerPose * p);
    grad.segment<6>(kPerPose * p) += rotation_6d_gradient(a, 2 * wr * off);
    grad.segment<3>(kPerPose * p + 6) += 2 * wt * D.translation();
  }
  return energy;
}

}  // namespace copvk
