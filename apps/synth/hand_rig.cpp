#include "synth/hand_rig.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <memory>

#include "cop/eigen_pose.h"
#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/hands/palm_frame.h"

namespace copvk::synth {
namespace {

// MANO joint numbers of each finger of copvk's hand, in the contact regions' order.
constexpr std::array<std::array<std::uint32_t, 3>, kFingers> kFingerJoints = {
    {{13, 14, 15}, {1, 2, 3}, {4, 5, 6}, {10, 11, 12}, {7, 8, 9}}};

// UmeTrack's hand closed past a power grasp, per finger (thumb first): the four angles of
// umetrack_bone_transforms, the first two at the knuckle (thumb: at its base). The generator
// closes each finger only until it touches.
constexpr std::array<std::array<double, 4>, kFingers> kUmeTrackGrasp = {{{0.6, 0.0, 0.8, 0.8},
                                                                         {0.0, 1.3, 1.6, 1.0},
                                                                         {0.0, 1.3, 1.6, 1.0},
                                                                         {0.0, 1.3, 1.6, 1.0},
                                                                         {0.0, 1.3, 1.6, 1.0}}};

// The WebXR hand closed past a power grasp, in the same layout (its first two angles: flexion
// and abduction at the knuckle, thumb: at its base).
constexpr std::array<std::array<double, 4>, kFingers> kWebXrGrasp = {{{0.6, 0.0, 0.8, 0.8},
                                                                      {1.3, 0.0, 1.6, 1.0},
                                                                      {1.3, 0.0, 1.6, 1.0},
                                                                      {1.3, 0.0, 1.6, 1.0},
                                                                      {1.3, 0.0, 1.6, 1.0}}};

Eigen::Isometry3d palm_of(const HandMesh& mesh) {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> offsets = {0};
  for (const auto& region : mesh.contact_regions) {
    for (std::uint32_t v : region)
      for (int k = 0; k < 3; ++k) {
        positions.push_back(float(mesh.vertices[3 * v + k]));
        normals.push_back(mesh.normals[3 * v + k]);
      }
    offsets.push_back(std::uint32_t(positions.size() / 3));
  }
  const auto palm = palm_frame(positions, normals, offsets, mesh.fingertip_regions);
  if (!palm) fail_input("synth: the hand's contact regions define no palm frame");
  return *palm;
}

}  // namespace

HandRig::HandRig(HandSide side) : side_(side), name_("copvk") {
  const auto model = std::make_shared<const CopvkHandModel>(make_copvk_hand(side));
  vertices_ = [model](std::span<const double> theta) {
    return pose_copvk_hand_vertices(*model, theta);
  };
  faces_ = model->faces;
  regions_ = model->contact_regions;
  vertex_count_ = model->vertex_count();
  lower_.assign(model->theta_min.begin(), model->theta_min.end());
  upper_.assign(model->theta_max.begin(), model->theta_max.end());
  open_ = copvk_hand_pose_open();
  closed_ = copvk_hand_pose_power_grasp(1.0);
  finger_of_value_.assign(lower_.size(), -1);
  for (int f = 0; f < kFingers; ++f)
    for (std::uint32_t j : kFingerJoints[f])
      for (int a = 0; a < 3; ++a) finger_of_value_[3 * (j - 1) + a] = f;
  for (std::size_t v = 0; v < model->skin.size(); ++v) {
    std::array<double, kFingers> on_finger{};
    for (int k = 0; k < 4; ++k)
      for (int f = 0; f < kFingers; ++f)
        for (std::uint32_t j : kFingerJoints[f])
          if (model->skin[v].joint[k] == j) on_finger[f] += model->skin[v].weight[k];
    const auto most = std::max_element(on_finger.begin(), on_finger.end());
    if (*most > 0.5) finger_vertices_[most - on_finger.begin()].push_back(std::uint32_t(v));
  }
}

HandRig::HandRig(HandSide side, const UmeTrackModel& m) : side_(side), name_("umetrack") {
  if (m.joint_limits.size() < std::size_t(UmeTrackModel::kAngles))
    fail_input("synth: the UmeTrack hand model has no joint limits");
  const auto model = std::make_shared<const UmeTrackModel>(m);
  const bool right = side == HandSide::Right;
  faces_ = umetrack_triangles(m, right);
  regions_ = umetrack_contact_regions(m);
  vertex_count_ = m.vertex_count();
  for (int k = 0; k < UmeTrackModel::kAngles; ++k) {
    lower_.push_back(m.joint_limits[std::size_t(k)][0]);
    upper_.push_back(m.joint_limits[std::size_t(k)][1]);
    closed_.push_back(kUmeTrackGrasp[std::size_t(k / 4)][std::size_t(k % 4)]);
    finger_of_value_.push_back(k / 4);
  }
  open_.assign(lower_.size(), 0.0);
  open_ = clamp(open_);
  closed_ = clamp(closed_);
  place_in_rig_frame([model, right](std::span<const double> angles, const auto& T) {
    return pose_umetrack(*model, angles, T, right);
  });
  // Bones 2 + 3f .. 4 + 3f move finger f (umetrack_bone_transforms).
  for (std::size_t v = 0; v < vertex_count_; ++v) {
    const double* w = &m.dense_bone_weights[v * UmeTrackModel::kFrames];
    for (int f = 0; f < kFingers; ++f)
      if (w[2 + 3 * f] + w[3 + 3 * f] + w[4 + 3 * f] > 0.5)
        finger_vertices_[std::size_t(f)].push_back(std::uint32_t(v));
  }
}

HandRig::HandRig(HandSide side, const WebXrHandModel& m) : side_(side), name_("webxr") {
  const auto model = std::make_shared<const WebXrHandModel>(m);
  const bool right = side == HandSide::Right;
  faces_ = webxr_hand_triangles(m, right);
  regions_ = webxr_contact_regions(m);
  vertex_count_ = m.vertex_count();
  for (int k = 0; k < WebXrHandModel::kAngles; ++k) {
    lower_.push_back(webxr_joint_limits()[std::size_t(k)][0]);
    upper_.push_back(webxr_joint_limits()[std::size_t(k)][1]);
    closed_.push_back(kWebXrGrasp[std::size_t(k / 4)][std::size_t(k % 4)]);
    finger_of_value_.push_back(k / 4);
  }
  open_ = clamp(std::vector<double>(lower_.size(), 0.0));
  closed_ = clamp(closed_);
  place_in_rig_frame([model, right](std::span<const double> angles, const auto& T) {
    return pose_webxr_hand(*model, angles, T, right);
  });
  finger_vertices_ = webxr_digit_vertices(m);
}

// Into the rig's frame: the open hand's palm frame onto copvk's open hand's, found with the
// hand posed in its own frame first.
void HandRig::place_in_rig_frame(PoseInFrame pose_in) {
  std::array<double, 16> identity{};
  identity[0] = identity[5] = identity[10] = identity[15] = 1;
  vertices_ = [pose_in, identity](std::span<const double> angles) {
    return pose_in(angles, identity);
  };
  const HandRig copvk_rig(side_);
  const Eigen::Isometry3d rig_from_model =
      palm_of(copvk_rig.pose(copvk_rig.closure_pose({}))) * palm_of(pose(open_)).inverse();
  const std::array<double, 16> T = cop::matrix4(rig_from_model);
  vertices_ = [pose_in, T](std::span<const double> angles) { return pose_in(angles, T); };
}

HandMesh HandRig::pose(std::span<const double> articulation) const {
  HandMesh mesh;
  mesh.vertices = vertices_(articulation);
  mesh.faces = faces_;
  const std::vector<float> as_float(mesh.vertices.begin(), mesh.vertices.end());
  mesh.normals = angle_weighted_normals(as_float, mesh.faces);
  mesh.contact_regions = regions_;
  mesh.fingertip_regions = kFingers;
  return mesh;
}

std::vector<double> HandRig::pose_vertices(std::span<const double> articulation) const {
  return vertices_(articulation);
}

std::vector<double> HandRig::clamp(std::span<const double> articulation) const {
  if (articulation.size() != lower_.size())
    fail_input("synth: " + std::to_string(articulation.size()) + " articulation values for the " +
               name_ + " hand, which takes " + std::to_string(lower_.size()));
  std::vector<double> out(articulation.begin(), articulation.end());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = std::clamp(out[i], lower_[i], upper_[i]);
  return out;
}

std::vector<double> HandRig::closure_pose(const Closure& closure) const {
  std::vector<double> theta = open_;
  for (std::size_t i = 0; i < theta.size(); ++i)
    if (const int f = finger_of_value_[i]; f >= 0)
      theta[i] = open_[i] + closure[std::size_t(f)] * (closed_[i] - open_[i]);
  return clamp(theta);
}

std::array<HandRig, 2> hand_rigs(const HandModel& model) {
  return std::visit(
      [](const auto& m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::monostate>)
          return std::array<HandRig, 2>{HandRig(HandSide::Left), HandRig(HandSide::Right)};
        else
          return std::array<HandRig, 2>{HandRig(HandSide::Left, m), HandRig(HandSide::Right, m)};
      },
      model);
}

Eigen::Vector3d HandRig::region_centroid(const HandMesh& mesh, std::size_t r) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::uint32_t v : mesh.contact_regions[r])
    c += Eigen::Vector3d(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
  return c / double(mesh.contact_regions[r].size());
}

}  // namespace copvk::synth
