#pragma once
// A generated bundle's true object pose in the camera frame, straight from its ground truth
// (independently of eval's own ground_truth_pose, which the tests check).
#include <Eigen/Geometry>
#include <cstddef>

#include "cop/eigen_pose.h"
#include "hit/bundle.h"

namespace copvk::test {

inline Eigen::Isometry3d truth_in_camera(const hit::Bundle& b, std::size_t i) {
  return cop::isometry(*b.ground_truth->T_world_from_camera[i]).inverse() *
         cop::isometry(*b.ground_truth->T_world_from_object[i]);
}

}  // namespace copvk::test
