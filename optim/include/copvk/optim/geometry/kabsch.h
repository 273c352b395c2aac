#pragma once
#include <Eigen/Core>
#include <span>

namespace copvk {

// The rigid transform T (rotation, det +1, and translation) minimising
// sum_i w_i |T from_i - to_i|^2 (Kabsch 1976, with the reflection fix). Needs three points not
// on one line with positive weight; throws copvk::Error (InvalidInput) otherwise.
Eigen::Matrix4d fit_rigid(std::span<const Eigen::Vector3d> from,
                          std::span<const Eigen::Vector3d> to,
                          std::span<const double> weights = {});

}  // namespace copvk
