#include "copvk/optim/geometry/kabsch.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "copvk/engine/error.h"

namespace copvk {

Eigen::Matrix4d fit_rigid(std::span<const Eigen::Vector3d> from,
                          std::span<const Eigen::Vector3d> to, std::span<const double> weights) {
  if (from.size() != to.size() || (!weights.empty() && weights.size() != from.size()))
    fail_input("fit_rigid: point lists of different lengths");
  double total = 0;
  Eigen::Vector3d mean_from = Eigen::Vector3d::Zero(), mean_to = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    total += w;
    mean_from += w * from[i];
    mean_to += w * to[i];
  }
  if (!(total > 0)) fail_input("fit_rigid: no weighted points");
  mean_from /= total;
  mean_to /= total;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    H += w * (from[i] - mean_from) * (to[i] - mean_to).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(1) > 1e-12 * std::max(1.0, s(0)))) fail_input("fit_rigid: the points lie on one line");
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = mean_to - R * mean_from;
  return T;
}

}  // namespace copvk
