#pragma once
// The parameters of one initialisation of a segment (docs/method.md, "Poses, optimiser and
// starts"): rotations as 6D vectors, translations in metres, either one pose shared by the
// segment's T frames (static segments, the Rigid baseline), one per frame (stable and unstable
// segments), or one shared pose with a correction of the hand's pose per frame (stable grasps
// of a noisy hand), and the object scale, optimised or held.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/pose/pose_gradients.h"

namespace copvk {

// CorrectedHand: the object is rigid in the hand (one shared T_hand_from_object, S) and the
// hand's estimated pose is corrected per frame by a rigid D_t in the hand frame, so that frame
// t's pose (the object in the estimated hand's frame) is D_t S. The geometric terms are
// evaluated at S, the masks at D_t S.
enum class PoseLayout { Shared, PerFrame, CorrectedHand };

// A Gaussian prior on the corrections D_t = (R_t, d_t), with the hand estimate's error as its
// standard deviations: weight * sum_t (|d_t|^2 / sigma_m^2 + |R_t - I|_F^2 / (2 sigma_rad^2)),
// |R - I|_F^2 being 2 theta^2 for a small turn theta.
struct HandCorrectionPrior {
  double weight = 0.003;
  double sigma_m = 0.01;
  double sigma_rad = 0.0873;  // 5 degrees
};

class PoseParameters {
 public:
  // Every frame starts from `initial` (T_frame_from_object) and `scale`.
  PoseParameters(PoseLayout layout, std::uint32_t frames, const Eigen::Isometry3d& initial,
                 double scale, bool optimise_scale);
  // Frame t starts from initial[t] (PerFrame, or CorrectedHand with the middle frame's pose
  // shared and the others reached by their corrections; one pose per frame).
  PoseParameters(PoseLayout layout, std::uint32_t frames,
                 std::span<const Eigen::Isometry3d> initial, double scale, bool optimise_scale);

  PoseLayout layout() const { return layout_; }
  std::uint32_t frames() const { return frames_; }
  bool optimises_scale() const { return optimise_scale_; }
  // Per pose 6 rotation and 3 translation values, then the scale where it is optimised.
  Eigen::VectorXd& values() { return values_; }
  const Eigen::VectorXd& values() const { return values_; }

  Eigen::Isometry3d pose(std::uint32_t frame) const;
  // Where the geometric terms see frame t's object: the shared pose for CorrectedHand, else
  // pose(t).
  Eigen::Isometry3d geometry_pose(std::uint32_t frame) const;
  double scale() const;
  // The T poses, row-major, as SegmentEnergies::evaluate takes them.
  std::vector<std::array<float, 16>> matrices() const;
  std::vector<std::array<float, 16>> geometry_matrices() const;
  // Whether every value is finite and the rotations can be rebuilt.
  bool valid() const;

  // dE/d values() from dE/d pose of each of the T frames (SegmentEvaluation::grad of this
  // initialisation) and, where not empty, dE/d geometry_pose of each
  // (SegmentEvaluation::geometry_grad).
  Eigen::VectorXd gradient(std::span<const PoseGradient> per_frame,
                           std::span<const PoseGradient> per_frame_geometry = {}) const;

  // The prior on the hand corrections (0 for the other layouts); its gradient is added into
  // `grad` (values().size() entries).
  double correction_prior(const HandCorrectionPrior& prior, Eigen::VectorXd& grad) const;
  // Frame t's correction D_t (identity for the other layouts).
  Eigen::Isometry3d correction(std::uint32_t frame) const;

 private:
  std::uint32_t poses() const {
    return layout_ == PoseLayout::Shared     ? 1
           : layout_ == PoseLayout::PerFrame ? frames_
                                             : frames_ + 1;
  }
  Eigen::Isometry3d block(std::uint32_t p) const;
  void set_pose(std::uint32_t p, const Eigen::Isometry3d& T);

  PoseLayout layout_;
  std::uint32_t frames_;
  bool optimise_scale_;
  double fixed_scale_;
  Eigen::VectorXd values_;
};

}  // namespace copvk
