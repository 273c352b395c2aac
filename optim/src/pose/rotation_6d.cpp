#include "copvk/optim/pose/rotation_6d.h"

#include <Eigen/Geometry>

namespace copvk {

Eigen::Matrix3d rotation_from_6d(const Rotation6d& a) {
  const Eigen::Vector3d a1 = a.head<3>(), a2 = a.tail<3>();
  const Eigen::Vector3d b1 = a1.normalized();
  const Eigen::Vector3d b2 = (a2 - b1.dot(a2) * b1).normalized();
  Eigen::Matrix3d r;
  r.row(0) = b1;
  r.row(1) = b2;
  r.row(2) = b1.cross(b2);
  return r;
}

Rotation6d rotation_to_6d(const Eigen::Matrix3d& rotation) {
  Rotation6d a;
  a << rotation.row(0).transpose(), rotation.row(1).transpose();
  return a;
}

Rotation6d rotation_6d_gradient(const Rotation6d& a, const Eigen::Matrix3d& dL_dR) {
  const Eigen::Vector3d a1 = a.head<3>(), a2 = a.tail<3>();
  const double n1 = a1.norm();
  const Eigen::Vector3d b1 = a1 / n1;
  const Eigen::Vector3d u = a2 - b1.dot(a2) * b1;
  const double nu = u.norm();
  const Eigen::Vector3d b2 = u / nu;
  const Eigen::Vector3d g3 = dL_dR.row(2).transpose();
  // b3 = b1 x b2
  Eigen::Vector3d g1 = dL_dR.row(0).transpose() + b2.cross(g3);
  const Eigen::Vector3d g2 = dL_dR.row(1).transpose() + g3.cross(b1);
  // b2 = u / |u|, u = a2 - (b1 . a2) b1
  const Eigen::Vector3d gu = (g2 - g2.dot(b2) * b2) / nu;
  const Eigen::Vector3d ga2 = gu - b1.dot(gu) * b1;
  g1 += -b1.dot(a2) * gu - b1.dot(gu) * a2;
  // b1 = a1 / |a1|
  const Eigen::Vector3d ga1 = (g1 - g1.dot(b1) * b1) / n1;
  Rotation6d out;
  out << ga1, ga2;
  return out;
}

}  // namespace copvk
