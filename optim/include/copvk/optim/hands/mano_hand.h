#pragma once
// The MANO hand layer (Romero et al. 2017) as the official code and the HOT3D/HaMeR tools
// evaluate it: shape blend shapes, joint regression, pose blend shapes from the 15 finger
// rotations (R - I), linear blend skinning over the 16-joint kinematic tree, then the
// translation. The hand pose is either the full 45 axis-angle values or PCA coefficients, and
// is relative to the model's mean hand unless `flat_hand_mean`.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/hands/hand_mesh.h"

namespace copvk {

struct ManoModel {
  static constexpr int kJoints = 16, kBetas = 10, kPoseBlend = 135, kHandPose = 45;
  std::vector<double> v_template;        // V x 3, metres
  std::vector<double> shapedirs;         // V x 3 x 10
  std::vector<double> posedirs;          // V x 3 x 135
  std::vector<double> J_regressor;       // 16 x V
  std::vector<double> weights;           // V x 16
  std::vector<int> parents;              // 16, -1 for the root
  std::vector<std::uint32_t> faces;      // F x 3
  std::vector<double> hands_components;  // 45 x 45, rows are components
  std::vector<double> hands_mean;        // 45
  std::size_t vertex_count() const { return v_template.size() / 3; }
};

struct ManoParams {
  std::array<double, 10> betas{};
  std::array<double, 3> global_orient{};  // axis-angle
  // 45 axis-angle values (15 joints), or as many PCA coefficients as `pca` says.
  std::vector<double> hand_pose = std::vector<double>(45, 0.0);
  bool pca = false;
  bool flat_hand_mean = false;
  std::array<double, 3> transl{};
};

struct ManoOutput {
  std::vector<double> vertices;  // V x 3
  std::vector<double> joints;    // 16 x 3, posed
};

// The full 45-value hand pose (mean added unless flat) of `p`.
std::vector<double> mano_full_hand_pose(const ManoModel& model, const ManoParams& p);
ManoOutput mano_forward(const ManoModel& model, const ManoParams& p);
// The posed hand as every hand model gives it; MANO ships no contact regions, so they come from
// the caller (copvk ships the authors' lists, assets/mano_contact_regions.json).
HandMesh mano_hand_mesh(const ManoModel& model, const ManoParams& p,
                        std::vector<std::vector<std::uint32_t>> contact_regions);

}  // namespace copvk
