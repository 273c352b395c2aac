#pragma once
// A hand model as the generator drives it: per-finger closure between a relaxed open hand and a
// power grasp, and the vertices and contact regions of each finger. Every model is posed in the
// rig's frame, copvk's hand frame: -z the palm normal, +x toward the middle finger, the thumb at
// +y on a right hand. Another model's wrist convention is turned into it by the transform that
// takes its open hand's palm frame (copvk/optim/hands/palm_frame.h) onto copvk's.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "copvk/optim/hands/copvk_hand.h"
#include "copvk/optim/hands/umetrack_hand.h"
#include "copvk/optim/hands/webxr_hand.h"

namespace copvk::synth {

// Fingers in the order of the contact regions: thumb, index, middle, ring, pinky.
constexpr int kFingers = 5;
using Closure = std::array<double, kFingers>;

class HandRig {
 public:
  // copvk's own hand.
  explicit HandRig(HandSide side);
  // UmeTrack's hand (HOT3D's), its contact regions derived as umetrack_contact_regions does.
  HandRig(HandSide side, const UmeTrackModel& model);
  // The WebXR generic hand, its contact regions derived by the same rule.
  HandRig(HandSide side, const WebXrHandModel& model);

  HandSide side() const { return side_; }
  const std::string& model_name() const { return name_; }
  std::size_t vertex_count() const { return vertex_count_; }
  std::size_t articulation_size() const { return lower_.size(); }
  const std::vector<std::vector<std::uint32_t>>& contact_regions() const { return regions_; }

  HandMesh pose(std::span<const double> articulation) const;
  // The posed vertices alone (V x 3), much cheaper than pose().
  std::vector<double> pose_vertices(std::span<const double> articulation) const;
  // Each finger's joints at its closure, 0 = open, 1 = power grasp (within the joint limits).
  std::vector<double> closure_pose(const Closure& closure) const;
  // The articulation clamped to the model's joint limits.
  std::vector<double> clamp(std::span<const double> articulation) const;
  // Vertices that move mostly with finger f.
  const std::vector<std::uint32_t>& finger_vertices(int f) const { return finger_vertices_[f]; }
  // Centroid of contact region r of a posed mesh (hand frame).
  static Eigen::Vector3d region_centroid(const HandMesh& mesh, std::size_t r);

 private:
  using PoseInFrame =
      std::function<std::vector<double>(std::span<const double>, const std::array<double, 16>&)>;
  // Poses another model in the rig's frame: `pose_in` poses it in a given frame of its own.
  void place_in_rig_frame(PoseInFrame pose_in);

  HandSide side_;
  std::string name_;
  std::function<std::vector<double>(std::span<const double>)> vertices_;
  std::vector<std::uint32_t> faces_;
  std::vector<std::vector<std::uint32_t>> regions_;
  std::size_t vertex_count_ = 0;
  // Per articulation value: its limits, and which finger it moves (-1: none).
  std::vector<double> lower_, upper_, open_, closed_;
  std::vector<int> finger_of_value_;
  std::array<std::vector<std::uint32_t>, kFingers> finger_vertices_;
};

// The hand model a timeline is generated with: copvk's own (monostate), UmeTrack's, or WebXR's.
using HandModel = std::variant<std::monostate, UmeTrackModel, WebXrHandModel>;

// The left and right rigs of a model.
std::array<HandRig, 2> hand_rigs(const HandModel& model);

}  // namespace copvk::synth
