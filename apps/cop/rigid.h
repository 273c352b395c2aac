#pragma once
// Rigid transforms as row-major 4x4 arrays (cop::Matrix4): products, inverses, interpolation.
#include "copvk/cop/timeline.h"

namespace copvk::cop {

Matrix4 identity4();
Matrix4 multiply(const Matrix4& a, const Matrix4& b);
// The inverse of a rigid transform (rotation and translation).
Matrix4 inverse_rigid(const Matrix4& m);
// Between a (w = 0) and b (w = 1): rotations by spherical interpolation of their quaternions,
// translations linearly.
Matrix4 interpolate_rigid(const Matrix4& a, const Matrix4& b, double w);

}  // namespace copvk::cop
