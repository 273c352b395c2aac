#pragma once
// copvk's own hand as the generator drives it: per-finger closure between the relaxed open hand
// and the power grasp, and the vertices and contact points of each finger.
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "copvk/optim/copvk_hand.h"

namespace copvk::synth {

// Fingers in the order of the contact regions: thumb, index, middle, ring, pinky.
constexpr int kFingers = 5;
using Closure = std::array<double, kFingers>;

class HandRig {
 public:
  explicit HandRig(HandSide side);

  HandSide side() const { return side_; }
  const CopvkHandModel& model() const { return model_; }
  HandMesh pose(std::span<const double> theta) const;
  // The posed vertices alone (V x 3), much cheaper than pose().
  std::vector<double> pose_vertices(std::span<const double> theta) const;
  // Each finger's joints at its closure, 0 = open, 1 = power grasp (within the joint limits).
  std::vector<double> closure_pose(const Closure& closure) const;
  // Vertices that move mostly with finger f.
  const std::vector<std::uint32_t>& finger_vertices(int f) const { return finger_vertices_[f]; }
  // Centroid of contact region r of a posed mesh (hand frame).
  static Eigen::Vector3d region_centroid(const HandMesh& mesh, std::size_t r);

 private:
  HandSide side_;
  CopvkHandModel model_;
  std::vector<double> open_, closed_;
  std::array<std::vector<std::uint32_t>, kFingers> finger_vertices_;
};

}  // namespace copvk::synth
