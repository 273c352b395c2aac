#pragma once
// A generated bundle's true object pose in the camera frame, straight from its ground truth
// (independently of eval's own ground_truth_pose, which the tests check).
#include <Eigen/Geometry>
#include <cstddef>

#include "hit/bundle.h"
#include "hit/eigen_pose.h"

namespace copvk::test {

inline Eigen::Isometry3d truth_in_camera(const hit::Bundle& b, std::size_t i) {
  return hit::isometry(*b.ground_truth->T_world_from_camera[i]).inverse() *
         hit::isometry(*b.ground_truth->T_world_from_object[i]);
}

}  // namespace copvk::test
