#include "copvk/optim/hands/copvk_hand.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk_hand_geometry.h"

namespace copvk {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Affine = Eigen::Matrix4d;

// Per joint (twist, flexion, abduction) ranges in radians, MANO's joint order.
struct JointRange {
  std::array<double, 3> lo, hi;
};

std::array<JointRange, 15> joint_ranges() {
  const JointRange pip{{-0.05, 0.0, -0.05}, {0.05, 1.9, 0.05}};
  const JointRange dip{{-0.05, 0.0, -0.05}, {0.05, 1.4, 0.05}};
  auto mcp = [](double adduct, double abduct) {
    return JointRange{{-0.10, -0.35, adduct}, {0.10, 1.6, abduct}};
  };
  return {{
      mcp(-0.10, 0.35),
      pip,
      dip,  // index
      mcp(-0.10, 0.10),
      pip,
      dip,  // middle
      mcp(-0.35, 0.10),
      pip,
      dip,  // pinky
      mcp(-0.10, 0.10),
      pip,
      dip,                                          // ring
      {{-0.25, -0.40, -0.15}, {0.50, 0.60, 0.60}},  // thumb CMC
      {{-0.15, -0.20, -0.15}, {0.15, 0.70, 0.15}},  // thumb MCP
      {{-0.05, -0.20, -0.05}, {0.05, 1.10, 0.05}},  // thumb IP
  }};
}

void set_limits(CopvkHandModel& model) {
  const auto ranges = joint_ranges();
  for (int j = 0; j < 15; ++j)
    for (int c = 0; c < 3; ++c) {
      model.theta_min[3 * j + c] = ranges[j].lo[c];
      model.theta_max[3 * j + c] = ranges[j].hi[c];
    }
}

void check_theta(std::span<const double> theta) {
  if (theta.size() != std::size_t(CopvkHandModel::kPose))
    fail_input("copvk hand: " + std::to_string(theta.size()) + " articulation values; expected 45");
  for (double v : theta)
    if (!std::isfinite(v)) fail_input("copvk hand: non-finite articulation value");
}

Mat3 frame_of(const CopvkHandModel& model, int j) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = model.joint_frames[j][3 * r + c];
  return m;
}

Vec3 position_of(const CopvkHandModel& model, int j) {
  const auto& p = model.joint_positions[j];
  return {p[0], p[1], p[2]};
}

Affine rigid(const Mat3& R, const Vec3& t) {
  Affine m = Affine::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

// exp([w]x) by Rodrigues' formula.
Mat3 exp_so3(const Vec3& w) {
  const double angle = w.norm();
  if (angle == 0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Vec3 articulation(const CopvkHandModel& model, std::span<const double> theta, int j) {
  const double s = model.side == HandSide::Left ? -1 : 1;
  const std::size_t k = 3 * (j - 1);
  return {s * theta[k], theta[k + 1], s * theta[k + 2]};
}

std::array<Affine, CopvkHandModel::kJoints> posed_transforms(const CopvkHandModel& model,
                                                             std::span<const double> theta) {
  std::array<Affine, CopvkHandModel::kJoints> G;
  G[0] = Affine::Identity();
  for (int j = 1; j < CopvkHandModel::kJoints; ++j) {
    const int p = model.parents[j];
    const Mat3 Fp = frame_of(model, p), Fj = frame_of(model, j);
    const Vec3 offset = Fp.transpose() * (position_of(model, j) - position_of(model, p));
    G[j] = G[p] * rigid(Fp.transpose() * Fj, offset) *
           rigid(exp_so3(articulation(model, theta, j)), Vec3::Zero());
  }
  return G;
}

std::vector<double> skin_vertices(const CopvkHandModel& model,
                                  const std::array<Affine, CopvkHandModel::kJoints>& G) {
  std::array<Affine, CopvkHandModel::kJoints> S;
  for (int j = 0; j < CopvkHandModel::kJoints; ++j) {
    const Mat3 F = frame_of(model, j);
    S[j] = G[j] * rigid(F.transpose(), -F.transpose() * position_of(model, j));
  }
  const std::size_t V = model.vertex_count();
  std::vector<double> out(3 * V);
  for (std::size_t v = 0; v < V; ++v) {
    const Eigen::Vector4d p(model.rest_vertices[3 * v], model.rest_vertices[3 * v + 1],
                            model.rest_vertices[3 * v + 2], 1.0);
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    for (int k = 0; k < 4; ++k)
      if (model.skin[v].weight[k] != 0)
        q += model.skin[v].weight[k] * (S[model.skin[v].joint[k]] * p);
    for (int c = 0; c < 3; ++c) out[3 * v + c] = q[c];
  }
  return out;
}

// The thumb's phalanges turn forward (toward +x) from its metacarpal: the straight construction
// posed at the thumb's MCP, taken as the rest shape.
void bend_thumb_at_rest(CopvkHandModel& model) {
  constexpr double turn = 0.3;
  constexpr int mcp = 14;
  const Mat3 F = frame_of(model, mcp);
  const Vec3 along = F.col(0);
  const Vec3 forward = (Vec3::UnitX() - Vec3::UnitX().dot(along) * along).normalized();
  const Vec3 local = turn * (F.transpose() * along.cross(forward));
  std::vector<double> theta(CopvkHandModel::kPose, 0.0);
  for (int c = 0; c < 3; ++c) theta[3 * (mcp - 1) + c] = local[c];
  const auto G = posed_transforms(model, theta);
  model.rest_vertices = skin_vertices(model, G);
  for (int j = 0; j < CopvkHandModel::kJoints; ++j) {
    model.joint_positions[j] = {G[j](0, 3), G[j](1, 3), G[j](2, 3)};
    model.joint_frames[j] = row_major(G[j].topLeftCorner<3, 3>());
  }
}

// The mirror across the x-z plane: y negated, frames M F M, triangles rewound.
void mirror_to_left(CopvkHandModel& model) {
  model.side = HandSide::Left;
  for (std::size_t i = 1; i < model.rest_vertices.size(); i += 3) model.rest_vertices[i] *= -1;
  for (std::size_t f = 0; f + 2 < model.faces.size(); f += 3)
    std::swap(model.faces[f + 1], model.faces[f + 2]);
  for (auto& p : model.joint_positions) p[1] *= -1;
  constexpr std::array<double, 3> m = {1, -1, 1};
  for (auto& frame : model.joint_frames)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) frame[3 * r + c] *= m[r] * m[c];
}

}  // namespace

CopvkHandModel make_copvk_hand(HandSide side) {
  CopvkHandModel model = copvk_right_hand_geometry();
  set_limits(model);
  bend_thumb_at_rest(model);
  if (side == HandSide::Left) mirror_to_left(model);
  return model;
}

std::vector<std::array<double, 16>> copvk_hand_joint_transforms(const CopvkHandModel& model,
                                                                std::span<const double> theta45) {
  check_theta(theta45);
  std::vector<std::array<double, 16>> out;
  for (const Affine& g : posed_transforms(model, theta45)) {
    std::array<double, 16> m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[4 * r + c] = g(r, c);
    out.push_back(m);
  }
  return out;
}

std::vector<double> pose_copvk_hand_vertices(const CopvkHandModel& model,
                                             std::span<const double> theta45) {
  check_theta(theta45);
  return skin_vertices(model, posed_transforms(model, theta45));
}

HandMesh pose_copvk_hand(const CopvkHandModel& model, std::span<const double> theta45) {
  HandMesh mesh;
  mesh.vertices = pose_copvk_hand_vertices(model, theta45);
  mesh.faces = model.faces;
  const std::vector<float> as_float(mesh.vertices.begin(), mesh.vertices.end());
  mesh.normals = angle_weighted_normals(as_float, mesh.faces);
  mesh.contact_regions = model.contact_regions;
  mesh.fingertip_regions = 5;
  return mesh;
}

std::vector<double> clamp_to_limits(const CopvkHandModel& model, std::span<const double> theta45) {
  check_theta(theta45);
  std::vector<double> out(theta45.begin(), theta45.end());
  for (int i = 0; i < CopvkHandModel::kPose; ++i)
    out[i] = std::clamp(out[i], model.theta_min[i], model.theta_max[i]);
  return out;
}

namespace {

// (twist, flexion, abduction) per joint, MANO's order, into theta.
std::vector<double> flatten(const std::array<std::array<double, 3>, 15>& joints) {
  std::vector<double> theta;
  for (const auto& j : joints) theta.insert(theta.end(), j.begin(), j.end());
  return theta;
}

}  // namespace

std::vector<double> copvk_hand_pose_open() {
  return flatten({{
      {0, 0.15, 0.0},
      {0, 0.25, 0},
      {0, 0.15, 0},  // index
      {0, 0.20, 0.0},
      {0, 0.30, 0},
      {0, 0.18, 0},  // middle
      {0, 0.30, 0.0},
      {0, 0.35, 0},
      {0, 0.22, 0},  // pinky
      {0, 0.25, 0.0},
      {0, 0.32, 0},
      {0, 0.20, 0},  // ring
      {0, 0.10, 0.10},
      {0, 0.15, 0},
      {0, 0.20, 0},  // thumb
  }});
}

std::vector<double> copvk_hand_pose_power_grasp(double closure) {
  if (!(closure >= 0 && closure <= 1)) fail_input("copvk hand: power grasp closure outside [0, 1]");
  const std::vector<double> grasp = flatten({{
      {0, 0.93, 0.0},
      {0, 0.58, 0},
      {0, 0.46, 0},  // index
      {0, 1.04, 0.0},
      {0, 0.62, 0},
      {0, 0.54, 0},  // middle
      {0, 0.68, 0.0},
      {0, 0.36, 0},
      {0, 0.44, 0},  // pinky
      {0, 0.95, 0.0},
      {0, 0.54, 0},
      {0, 0.58, 0},  // ring
      {0.2, 0.55, 0.55},
      {0, 0.6, 0},
      {0, 0.9, 0},  // thumb
  }});
  std::vector<double> theta = copvk_hand_pose_open();
  for (std::size_t i = 0; i < theta.size(); ++i) theta[i] = std::lerp(theta[i], grasp[i], closure);
  return theta;
}

}  // namespace copvk
