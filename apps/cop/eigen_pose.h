#pragma once
// A timeline's row-major 4x4 rigid transforms as Eigen isometries and back.
#include <Eigen/Geometry>

#include "copvk/cop/timeline.h"

namespace copvk::cop {

inline Eigen::Isometry3d isometry(const Matrix4& m) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out.matrix()(r, c) = m[4 * r + c];
  return out;
}

inline Matrix4 matrix4(const Eigen::Isometry3d& m) {
  Matrix4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = m.matrix()(r, c);
  return out;
}

}  // namespace copvk::cop
