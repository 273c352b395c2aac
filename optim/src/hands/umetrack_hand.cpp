#include "copvk/optim/hands/umetrack_hand.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "copvk/optim/geometry/mesh_normals.h"
#include "skinned_contact_regions.h"

#include "copvk/engine/error.h"

namespace copvk {
namespace {

using Affine = Eigen::Matrix4d;

Affine about_rest(const std::array<double, 3>& axis, const std::array<double, 3>& rest,
                  double angle) {
  const Eigen::Vector3d a(axis[0], axis[1], axis[2]), p(rest[0], rest[1], rest[2]);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, a.normalized()).toRotationMatrix();
  Affine m = Affine::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = p - R * p;
  return m;
}

std::array<double, 16> row_major_affine(const Affine& m) {
  std::array<double, 16> out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out[4 * i + j] = m(i, j);
  return out;
}

}  // namespace

std::vector<std::array<double, 16>> umetrack_bone_transforms(const UmeTrackModel& model,
                                                             std::span<const double> angles) {
  if (angles.size() < std::size_t(UmeTrackModel::kAngles))
    fail_input("UmeTrack: " + std::to_string(angles.size()) + " joint angles; expected at least " +
               std::to_string(UmeTrackModel::kAngles));
  if (model.joint_rotation_axes.size() < std::size_t(UmeTrackModel::kAngles) ||
      model.joint_rest_positions.size() < std::size_t(UmeTrackModel::kAngles))
    fail_input("UmeTrack: the model has fewer than 20 joints");
  std::vector<std::array<double, 16>> frames = {row_major_affine(Affine::Identity()),
                                                row_major_affine(Affine::Identity())};
  for (int finger = 0; finger < 5; ++finger) {
    Affine chain = Affine::Identity();
    for (int dof = 0; dof < 4; ++dof) {
      const int j = 4 * finger + dof;
      chain = chain *
              about_rest(model.joint_rotation_axes[j], model.joint_rest_positions[j], angles[j]);
      if (dof >= 1) frames.push_back(row_major_affine(chain));
    }
  }
  return frames;
}

std::vector<double> pose_umetrack(const UmeTrackModel& model, std::span<const double> angles,
                                  const std::array<double, 16>& T_world_from_wrist,
                                  bool right_hand) {
  const std::size_t V = model.vertex_count();
  if (model.dense_bone_weights.size() != V * UmeTrackModel::kFrames)
    fail_input("UmeTrack: the model has " + std::to_string(model.dense_bone_weights.size()) +
               " bone weights; expected V x 17 = " + std::to_string(V * UmeTrackModel::kFrames));
  const auto bones = umetrack_bone_transforms(model, angles);
  Affine wrist;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) wrist(i, j) = T_world_from_wrist[4 * i + j];
  if (right_hand) wrist.col(0) *= -1;
  std::vector<double> out(V * 3);
  for (std::size_t v = 0; v < V; ++v) {
    const Eigen::Vector4d p(model.mesh_vertices[3 * v], model.mesh_vertices[3 * v + 1],
                            model.mesh_vertices[3 * v + 2], 1.0);
    Eigen::Vector4d skinned = Eigen::Vector4d::Zero();
    for (int b = 0; b < UmeTrackModel::kFrames; ++b) {
      const double w = model.dense_bone_weights[v * UmeTrackModel::kFrames + b];
      if (w == 0) continue;
      Affine m;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m(i, j) = bones[b][4 * i + j];
      skinned += w * (m * p);
    }
    const Eigen::Vector4d world = wrist * skinned;
    for (int c = 0; c < 3; ++c) out[3 * v + c] = world[c];
  }
  return out;
}

std::vector<std::uint32_t> umetrack_triangles(const UmeTrackModel& model, bool right_hand) {
  std::vector<std::uint32_t> t = model.mesh_triangles;
  if (right_hand)
    for (std::size_t i = 0; i + 2 < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  return t;
}

namespace {

constexpr int kWristBone = 1;

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

std::vector<std::vector<std::uint32_t>> umetrack_contact_regions(const UmeTrackModel& m) {
  const std::size_t V = m.vertex_count();
  if (m.dense_bone_weights.size() != V * UmeTrackModel::kFrames ||
      m.joint_rotation_axes.size() < std::size_t(UmeTrackModel::kAngles))
    fail_input("UmeTrack: the model lacks bone weights or joints");
  SkinnedHandRest hand;
  hand.vertices = m.mesh_vertices;
  hand.triangles = m.mesh_triangles;
  hand.bone = dominant_bones(m.dense_bone_weights, UmeTrackModel::kFrames);
  hand.palm_bone = kWristBone;
  for (int f = 0; f < 5; ++f) {
    // Finger f's last joint is angle 4f + 3; it turns bone 2 + 3f + 2 (umetrack_bone_transforms).
    const int j = 4 * f + 3;
    hand.fingers[std::size_t(f)] = {.last_bone = 2 + 3 * f + 2,
                                    .last_joint = vec(m.joint_rest_positions[std::size_t(j)]),
                                    .flex_axis = vec(m.joint_rotation_axes[std::size_t(j)])};
  }
  hand.wrist = Eigen::Vector3d::Zero();
  hand.index_knuckle = vec(m.joint_rest_positions[4]);
  hand.middle_knuckle = vec(m.joint_rest_positions[8]);
  hand.ring_knuckle = vec(m.joint_rest_positions[12]);
  return skinned_contact_regions(hand);
}

HandMesh umetrack_hand_mesh(const UmeTrackModel& model, std::span<const double> joint_angles,
                            const std::array<double, 16>& T_world_from_wrist, bool right_hand) {
  HandMesh mesh;
  mesh.vertices = pose_umetrack(model, joint_angles, T_world_from_wrist, right_hand);
  mesh.faces = umetrack_triangles(model, right_hand);
  const std::vector<float> vf(mesh.vertices.begin(), mesh.vertices.end());
  mesh.normals = angle_weighted_normals(vf, mesh.faces);
  mesh.contact_regions = umetrack_contact_regions(model);
  return mesh;
}

}  // namespace copvk
