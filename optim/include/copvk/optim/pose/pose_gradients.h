#pragma once
// Chains per-vertex gradients of posed object vertices to the pose that placed them:
// p = R (s v) + t and posed normals n = R n_object give
//   dE/dR = sum_v g_v (s v)^T + sum_n g_n n_object^T,  dE/dt = sum_v g_v,
//   dE/ds = sum_v g_v . (R v).
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "copvk/engine/geometry_energies.h"

namespace copvk {

struct PoseGradient {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();  // dE/dR, entry (i, j) = dE/dR_ij
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 0;  // this pose's share of dE/ds
};

// `grad_vertices`: poses.size() x V x 3, in the frame the poses map into. `grad_normals` as
// GeometryResult gives them (may be empty).
std::vector<PoseGradient> chain_to_poses(
    std::span<const float> object_vertices, std::span<const float> object_normals,
    std::span<const std::array<float, 16>> poses, std::span<const float> pose_scales,
    std::span<const float> grad_vertices,
    std::span<const GeometryResult::NormalGradient> grad_normals = {});

// Camera-frame vertex gradients of one image to the frame whose points T_camera_from_frame maps
// into the camera: g_frame = A^T g_camera, A its rotation block; added into `out`.
void add_camera_gradients(const std::array<float, 16>& T_camera_from_frame,
                          std::span<const float> grad_camera, std::span<float> out);

}  // namespace copvk
