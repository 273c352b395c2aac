#include "copvk/optim/hands/webxr_hand.h"

#include <Eigen/Geometry>

#include "copvk/engine/error.h"
#include "skinned_contact_regions.h"

namespace copvk {
namespace {

using Affine = Eigen::Matrix4d;
constexpr int kWristJoint = 0;

// Digit d's joints in order from its metacarpal to its tip (the thumb has four, the fingers
// five), and the joints its four angles turn (the first takes flexion and abduction).
std::vector<int> digit_joints(int d) {
  if (d == 0) return {1, 2, 3, 4};
  const int base = 5 * d;
  return {base, base + 1, base + 2, base + 3, base + 4};
}

std::array<int, 3> moving_joints(int d) {
  return d == 0 ? std::array<int, 3>{1, 2, 3} : std::array<int, 3>{5 * d + 1, 5 * d + 2, 5 * d + 3};
}

Affine affine(const std::array<double, 16>& m) {
  Affine a;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a(i, j) = m[std::size_t(4 * i + j)];
  return a;
}

Eigen::Vector3d origin(const std::array<double, 16>& m) { return {m[3], m[7], m[11]}; }

Eigen::Vector3d axis(const std::array<double, 16>& m, int column) {
  return Eigen::Vector3d(m[std::size_t(column)], m[std::size_t(4 + column)],
                         m[std::size_t(8 + column)])
      .normalized();
}

// Flexion turns a joint about its -x, curling its -z (the bone) toward its -y (the palm).
Affine joint_turn(double flexion, double abduction) {
  Affine m = Affine::Identity();
  m.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(abduction, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(flexion, -Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return m;
}

// The joints' posed transforms (model frame) for 20 angles.
std::array<Affine, WebXrHandModel::kJoints> posed_joints(const WebXrHandModel& model,
                                                         std::span<const double> angles) {
  std::array<Affine, WebXrHandModel::kJoints> posed;
  for (int j = 0; j < WebXrHandModel::kJoints; ++j)
    posed[std::size_t(j)] = affine(model.rest[std::size_t(j)]);
  for (int d = 0; d < 5; ++d) {
    const std::array<int, 3> moving = moving_joints(d);
    int parent = kWristJoint;
    for (int j : digit_joints(d)) {
      Affine turn = Affine::Identity();
      for (int k = 0; k < 3; ++k)
        if (moving[std::size_t(k)] == j)
          turn = joint_turn(angles[std::size_t(4 * d + (k == 0 ? 0 : k + 1))],
                            k == 0 ? angles[std::size_t(4 * d + 1)] : 0.0);
      const Affine parent_from_joint =
          affine(model.rest[std::size_t(parent)]).inverse() * affine(model.rest[std::size_t(j)]);
      posed[std::size_t(j)] = posed[std::size_t(parent)] * parent_from_joint * turn;
      parent = j;
    }
  }
  return posed;
}

// Vertex v's weight on each joint.
std::array<double, WebXrHandModel::kJoints> joint_weights(const WebXrHandModel& model,
                                                          std::size_t v) {
  std::array<double, WebXrHandModel::kJoints> w{};
  for (int k = 0; k < 4; ++k)
    w[model.skin_joints[v][std::size_t(k)]] += model.skin_weights[v][std::size_t(k)];
  return w;
}

// Each vertex's joint of largest weight.
std::vector<int> dominant_joints(const WebXrHandModel& model) {
  std::vector<int> out(model.vertex_count());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto w = joint_weights(model, v);
    out[v] = int(std::max_element(w.begin(), w.end()) - w.begin());
  }
  return out;
}

void check(const WebXrHandModel& model) {
  const std::size_t V = model.vertex_count();
  if (model.skin_joints.size() != V || model.skin_weights.size() != V)
    fail_input("WebXR hand: " + std::to_string(model.skin_joints.size()) + " skinned vertices of " +
               std::to_string(V));
  for (const auto& joints : model.skin_joints)
    for (std::uint32_t j : joints)
      if (j >= std::uint32_t(WebXrHandModel::kJoints))
        fail_input("WebXR hand: a vertex bound to joint " + std::to_string(j) + " of 25");
}

}  // namespace

const std::array<std::array<double, 2>, WebXrHandModel::kAngles>& webxr_joint_limits() {
  static const std::array<std::array<double, 2>, WebXrHandModel::kAngles> limits = {
      {{-0.3, 1.0}, {-0.5, 0.8},   {-0.2, 1.0}, {-0.3, 1.4},    // thumb: base, base, MCP, IP
       {-0.4, 1.6}, {-0.35, 0.35}, {0.0, 1.9},  {-0.1, 1.4},    // index: MCP, MCP, PIP, DIP
       {-0.4, 1.6}, {-0.35, 0.35}, {0.0, 1.9},  {-0.1, 1.4},    // middle
       {-0.4, 1.6}, {-0.35, 0.35}, {0.0, 1.9},  {-0.1, 1.4},    // ring
       {-0.4, 1.6}, {-0.35, 0.35}, {0.0, 1.9},  {-0.1, 1.4}}};  // pinky
  return limits;
}

bool webxr_mesh_is_right_hand(const WebXrHandModel& model) {
  const Eigen::Vector3d wrist = origin(model.rest[kWristJoint]);
  const Eigen::Vector3d fingers = (origin(model.rest[11]) - wrist).normalized();
  const Eigen::Vector3d palm_normal = -axis(model.rest[kWristJoint], 1);
  const Eigen::Vector3d thumb = origin(model.rest[2]) - origin(model.rest[11]);
  return fingers.cross(palm_normal).dot(thumb) > 0;
}

std::vector<double> pose_webxr_hand(const WebXrHandModel& model, std::span<const double> angles,
                                    const std::array<double, 16>& T_world_from_model,
                                    bool right_hand) {
  check(model);
  if (angles.size() < std::size_t(WebXrHandModel::kAngles))
    fail_input("WebXR hand: " + std::to_string(angles.size()) + " joint angles; expected " +
               std::to_string(WebXrHandModel::kAngles));
  const auto posed = posed_joints(model, angles);
  std::array<Affine, WebXrHandModel::kJoints> skin;
  for (int j = 0; j < WebXrHandModel::kJoints; ++j)
    skin[std::size_t(j)] = posed[std::size_t(j)] * affine(model.inverse_bind[std::size_t(j)]);
  Affine world = affine(T_world_from_model);
  if (right_hand != model.right_hand) world.col(0) *= -1;
  std::vector<double> out(3 * model.vertex_count());
  for (std::size_t v = 0; v < model.vertex_count(); ++v) {
    const Eigen::Vector4d p(model.mesh_vertices[3 * v], model.mesh_vertices[3 * v + 1],
                            model.mesh_vertices[3 * v + 2], 1.0);
    Eigen::Vector4d skinned = Eigen::Vector4d::Zero();
    for (int k = 0; k < 4; ++k)
      if (const double w = model.skin_weights[v][std::size_t(k)]; w != 0)
        skinned += w * (skin[model.skin_joints[v][std::size_t(k)]] * p);
    const Eigen::Vector4d q = world * skinned;
    for (int c = 0; c < 3; ++c) out[3 * v + std::size_t(c)] = q[c];
  }
  return out;
}

std::vector<std::uint32_t> webxr_hand_triangles(const WebXrHandModel& model, bool right_hand) {
  std::vector<std::uint32_t> t = model.mesh_triangles;
  if (right_hand != model.right_hand)
    for (std::size_t i = 0; i + 2 < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  return t;
}

std::vector<std::vector<std::uint32_t>> webxr_contact_regions(const WebXrHandModel& model) {
  check(model);
  // The fingers' metacarpals do not move: their vertices are the palm's. A tip joint is the
  // end of its distal phalanx.
  std::vector<int> bone = dominant_joints(model);
  for (int& b : bone)
    if (b >= 5 && b % 5 == 0)
      b = kWristJoint;
    else if (b % 5 == 4)
      b -= 1;
  SkinnedHandRest hand;
  hand.vertices = model.mesh_vertices;
  hand.triangles = model.mesh_triangles;
  hand.bone = std::move(bone);
  hand.palm_bone = kWristJoint;
  for (int d = 0; d < 5; ++d) {
    const int last = moving_joints(d)[2];
    hand.fingers[std::size_t(d)] = {.last_bone = last,
                                    .last_joint = origin(model.rest[std::size_t(last)]),
                                    .flex_axis = -axis(model.rest[std::size_t(last)], 0)};
  }
  hand.wrist = origin(model.rest[kWristJoint]);
  hand.index_knuckle = origin(model.rest[6]);
  hand.middle_knuckle = origin(model.rest[11]);
  hand.ring_knuckle = origin(model.rest[16]);
  return skinned_contact_regions(hand);
}

std::array<std::vector<std::uint32_t>, 5> webxr_digit_vertices(const WebXrHandModel& model) {
  check(model);
  std::array<std::vector<std::uint32_t>, 5> out;
  for (std::size_t v = 0; v < model.vertex_count(); ++v) {
    const auto w = joint_weights(model, v);
    for (int d = 0; d < 5; ++d) {
      // The fingers' metacarpals do not move; the thumb's does.
      const std::vector<int> joints = digit_joints(d);
      double on_digit = 0;
      for (std::size_t i = d == 0 ? 0 : 1; i < joints.size(); ++i)
        on_digit += w[std::size_t(joints[i])];
      if (on_digit > 0.5) out[std::size_t(d)].push_back(std::uint32_t(v));
    }
  }
  return out;
}

}  // namespace copvk
