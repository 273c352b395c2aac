#pragma once
// The parameters of one initialisation of a segment (SPEC.md "Parameters"): rotations as 6D
// vectors, translations in metres, either one pose shared by the segment's T frames (static
// segments, the Rigid baseline) or one per frame (stable and unstable segments), and the
// object scale, optimised or held.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/pose_gradients.h"

namespace copvk {

enum class PoseLayout { Shared, PerFrame };

class PoseParameters {
 public:
  // Every frame starts from `initial` (T_frame_from_object) and `scale`.
  PoseParameters(PoseLayout layout, std::uint32_t frames, const Eigen::Isometry3d& initial,
                 double scale, bool optimise_scale);
  // Frame t starts from initial[t] (PerFrame layout; one pose per frame).
  PoseParameters(std::uint32_t frames, std::span<const Eigen::Isometry3d> initial, double scale,
                 bool optimise_scale);

  PoseLayout layout() const { return layout_; }
  std::uint32_t frames() const { return frames_; }
  bool optimises_scale() const { return optimise_scale_; }
  // Per pose 6 rotation and 3 translation values, then the scale where it is optimised.
  Eigen::VectorXd& values() { return values_; }
  const Eigen::VectorXd& values() const { return values_; }

  Eigen::Isometry3d pose(std::uint32_t frame) const;
  double scale() const;
  // The T poses, row-major, as SegmentEnergies::evaluate takes them.
  std::vector<std::array<float, 16>> matrices() const;
  // Whether every value is finite and the rotations can be rebuilt.
  bool valid() const;

  // dE/d values() from dE/d pose of each of the T frames (SegmentEvaluation::grad of this
  // initialisation).
  Eigen::VectorXd gradient(std::span<const PoseGradient> per_frame) const;

 private:
  std::uint32_t poses() const { return layout_ == PoseLayout::Shared ? 1 : frames_; }
  void set_pose(std::uint32_t p, const Eigen::Isometry3d& T);

  PoseLayout layout_;
  std::uint32_t frames_;
  bool optimise_scale_;
  double fixed_scale_;
  Eigen::VectorXd values_;
};

}  // namespace copvk
