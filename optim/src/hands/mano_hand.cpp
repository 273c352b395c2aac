#include "copvk/optim/hands/mano_hand.h"

#include <Eigen/Geometry>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"

namespace copvk {
namespace {

Eigen::Matrix3d rodrigues(double x, double y, double z) {
  const Eigen::Vector3d w(x, y, z);
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

std::vector<double> mano_full_hand_pose(const ManoModel& m, const ManoParams& p) {
  std::vector<double> pose(ManoModel::kHandPose, 0.0);
  if (p.pca) {
    if (p.hand_pose.size() > std::size_t(ManoModel::kHandPose))
      fail_input("MANO: " + std::to_string(p.hand_pose.size()) +
                 " PCA coefficients; the model has 45 components");
    for (std::size_t c = 0; c < p.hand_pose.size(); ++c)
      for (int i = 0; i < ManoModel::kHandPose; ++i)
        pose[i] += p.hand_pose[c] * m.hands_components[c * ManoModel::kHandPose + i];
  } else {
    if (p.hand_pose.size() != std::size_t(ManoModel::kHandPose))
      fail_input("MANO: " + std::to_string(p.hand_pose.size()) +
                 " hand pose values; expected 45 (15 joints x axis-angle)");
    pose = p.hand_pose;
  }
  if (!p.flat_hand_mean)
    for (int i = 0; i < ManoModel::kHandPose; ++i) pose[i] += m.hands_mean[i];
  return pose;
}

ManoOutput mano_forward(const ManoModel& m, const ManoParams& p) {
  const std::size_t V = m.vertex_count();
  constexpr int J = ManoModel::kJoints;
  std::vector<double> v(m.v_template);
  for (std::size_t i = 0; i < V * 3; ++i)
    for (int k = 0; k < ManoModel::kBetas; ++k)
      v[i] += m.shapedirs[i * ManoModel::kBetas + k] * p.betas[k];
  std::vector<Eigen::Vector3d> joints(J, Eigen::Vector3d::Zero());
  for (int j = 0; j < J; ++j)
    for (std::size_t u = 0; u < V; ++u)
      joints[j] += m.J_regressor[j * V + u] * Eigen::Vector3d(v[3 * u], v[3 * u + 1], v[3 * u + 2]);
  const std::vector<double> hand = mano_full_hand_pose(m, p);
  std::vector<Eigen::Matrix3d> R(J);
  R[0] = rodrigues(p.global_orient[0], p.global_orient[1], p.global_orient[2]);
  for (int j = 1; j < J; ++j)
    R[j] = rodrigues(hand[3 * (j - 1)], hand[3 * (j - 1) + 1], hand[3 * (j - 1) + 2]);
  std::array<double, ManoModel::kPoseBlend> feature{};
  for (int j = 1; j < J; ++j)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        feature[9 * (j - 1) + 3 * a + b] = R[j](a, b) - (a == b ? 1.0 : 0.0);
  for (std::size_t i = 0; i < V * 3; ++i)
    for (int k = 0; k < ManoModel::kPoseBlend; ++k)
      v[i] += m.posedirs[i * ManoModel::kPoseBlend + k] * feature[k];
  // Global joint transforms G_j, then skinning transforms G_j [I | -J_j].
  std::vector<Eigen::Matrix4d> G(J), A(J);
  for (int j = 0; j < J; ++j) {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topLeftCorner<3, 3>() = R[j];
    const int parent = m.parents[j];
    local.topRightCorner<3, 1>() =
        parent < 0 ? joints[j] : Eigen::Vector3d(joints[j] - joints[parent]);
    G[j] = parent < 0 ? local : Eigen::Matrix4d(G[parent] * local);
    A[j] = G[j];
    A[j].topRightCorner<3, 1>() -= G[j].topLeftCorner<3, 3>() * joints[j];
  }
  const Eigen::Vector3d t(p.transl[0], p.transl[1], p.transl[2]);
  ManoOutput out;
  out.vertices.resize(V * 3);
  for (std::size_t u = 0; u < V; ++u) {
    Eigen::Matrix4d blend = Eigen::Matrix4d::Zero();
    for (int j = 0; j < J; ++j) blend += m.weights[u * J + j] * A[j];
    const Eigen::Vector3d posed =
        blend.topLeftCorner<3, 3>() * Eigen::Vector3d(v[3 * u], v[3 * u + 1], v[3 * u + 2]) +
        blend.topRightCorner<3, 1>() + t;
    for (int c = 0; c < 3; ++c) out.vertices[3 * u + c] = posed[c];
  }
  for (int j = 0; j < J; ++j) {
    const Eigen::Vector3d g = G[j].topRightCorner<3, 1>() + t;
    out.joints.insert(out.joints.end(), {g[0], g[1], g[2]});
  }
  return out;
}

HandMesh mano_hand_mesh(const ManoModel& model, const ManoParams& p,
                        std::vector<std::vector<std::uint32_t>> contact_regions) {
  HandMesh mesh;
  mesh.vertices = mano_forward(model, p).vertices;
  mesh.faces = model.faces;
  const std::vector<float> vf(mesh.vertices.begin(), mesh.vertices.end());
  mesh.normals = angle_weighted_normals(vf, mesh.faces);
  mesh.contact_regions = std::move(contact_regions);
  return mesh;
}

}  // namespace copvk
