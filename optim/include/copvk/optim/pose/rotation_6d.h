#pragma once
// The paper's rotation parameters (docs/method.md, "Poses, optimiser and starts"): the first
// two rows of R, rebuilt by Gram-Schmidt (as PyTorch3D's rotation_6d_to_matrix):
// b1 = a1 / |a1|, b2 = the unit part of a2 orthogonal to b1, b3 = b1 x b2, R = rows (b1, b2, b3).
#include <Eigen/Core>

namespace copvk {

using Rotation6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d rotation_from_6d(const Rotation6d& a);
Rotation6d rotation_to_6d(const Eigen::Matrix3d& rotation);
// dL/da from dL/dR (the vector-Jacobian product of rotation_from_6d at a).
Rotation6d rotation_6d_gradient(const Rotation6d& a, const Eigen::Matrix3d& dL_dR);

}  // namespace copvk
