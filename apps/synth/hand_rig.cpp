#include "synth/hand_rig.h"

#include <algorithm>

namespace copvk::synth {
namespace {

// MANO joint numbers of each finger, in the contact regions' order.
constexpr std::array<std::array<std::uint32_t, 3>, kFingers> kFingerJoints = {
    {{13, 14, 15}, {1, 2, 3}, {4, 5, 6}, {10, 11, 12}, {7, 8, 9}}};

int finger_of_joint(std::uint32_t joint) {
  for (int f = 0; f < kFingers; ++f)
    for (std::uint32_t j : kFingerJoints[f])
      if (j == joint) return f;
  return -1;
}

}  // namespace

HandRig::HandRig(HandSide side)
    : side_(side),
      model_(make_copvk_hand(side)),
      open_(copvk_hand_pose_open()),
      closed_(copvk_hand_pose_power_grasp(1.0)) {
  for (std::size_t v = 0; v < model_.skin.size(); ++v) {
    std::array<double, kFingers> on_finger{};
    for (int k = 0; k < 4; ++k) {
      const int f = finger_of_joint(model_.skin[v].joint[k]);
      if (f >= 0) on_finger[f] += model_.skin[v].weight[k];
    }
    const auto most = std::max_element(on_finger.begin(), on_finger.end());
    if (*most > 0.5)
      finger_vertices_[most - on_finger.begin()].push_back(static_cast<std::uint32_t>(v));
  }
}

HandMesh HandRig::pose(std::span<const double> theta) const {
  return pose_copvk_hand(model_, theta);
}

std::vector<double> HandRig::pose_vertices(std::span<const double> theta) const {
  return pose_copvk_hand_vertices(model_, theta);
}

std::vector<double> HandRig::closure_pose(const Closure& closure) const {
  std::vector<double> theta = open_;
  for (int f = 0; f < kFingers; ++f)
    for (std::uint32_t j : kFingerJoints[f])
      for (int a = 0; a < 3; ++a) {
        const std::size_t i = 3 * (j - 1) + a;
        theta[i] = open_[i] + closure[f] * (closed_[i] - open_[i]);
      }
  return clamp_to_limits(model_, theta);
}

Eigen::Vector3d HandRig::region_centroid(const HandMesh& mesh, std::size_t r) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::uint32_t v : mesh.contact_regions[r])
    c += Eigen::Vector3d(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
  return c / double(mesh.contact_regions[r].size());
}

}  // namespace copvk::synth
