#include "cop/rigid.h"

#include <Eigen/Geometry>

namespace copvk::cop {
namespace {

Eigen::Matrix3d rotation(const Matrix4& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[4 * i + j];
  return r;
}

Matrix4 compose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Matrix4 m = identity4();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r(i, j);
    m[4 * i + 3] = t[i];
  }
  return m;
}

}  // namespace

Matrix4 identity4() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[4 * i + j] += a[4 * i + k] * b[4 * k + j];
  return c;
}

Matrix4 inverse_rigid(const Matrix4& m) {
  const Eigen::Matrix3d rt = rotation(m).transpose();
  return compose(rt, -rt * Eigen::Vector3d(m[3], m[7], m[11]));
}

Matrix4 interpolate_rigid(const Matrix4& a, const Matrix4& b, double w) {
  const Eigen::Quaterniond qa(rotation(a)), qb(rotation(b));
  const Eigen::Vector3d ta(a[3], a[7], a[11]), tb(b[3], b[7], b[11]);
  return compose(qa.slerp(w, qb).toRotationMatrix(), (1 - w) * ta + w * tb);
}

}  // namespace copvk::cop
