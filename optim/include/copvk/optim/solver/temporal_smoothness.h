#pragma once
// HOMan's temporal smoothness of the object (Hasson et al. 2021, the baseline the paper compares
// with): the mean squared displacement of the object's vertices between consecutive frames,
// measured in the camera frame. For a rigid object it has a closed form in the vertices' first
// and second moments, so it costs O(T) per initialisation and needs no GPU pass:
//   mean_v |D (s v) + d|^2 = s^2 tr(D M D^T) + 2 s d^T D m + d^T d,
// with D, d the differences of consecutive poses' rotation blocks and translations, m the mean
// and M the mean outer product of the object-frame vertices.
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "copvk/optim/pose/pose_gradients.h"

namespace copvk {

struct VertexMoments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();    // m
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // M = mean v v^T
};

// `vertices`: xyz each.
VertexMoments vertex_moments(std::span<const float> vertices);

struct TemporalSmoothness {
  double weight = 0;  // on the sum over consecutive frame pairs, m^2
  VertexMoments moments;
  std::vector<Eigen::Isometry3d> camera_from_frame;  // T, into the frames' cameras
};

// The weighted energy of one initialisation's T poses (T_frame_from_object, row-major) at
// `scale`; its gradient is added into `grad` (T entries).
double add_temporal_smoothness(const TemporalSmoothness& smoothness,
                               std::span<const std::array<float, 16>> poses, double scale,
                               std::span<PoseGradient> grad);

}  // namespace copvk
