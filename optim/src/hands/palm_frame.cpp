#include "copvk/optim/hands/palm_frame.h"

#include <Eigen/Eigenvalues>

namespace copvk {
namespace {

Eigen::Vector3d point(std::span<const float> xyz, std::uint32_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

// The mean of `xyz` over region r's vertices (each region counts once, whatever its size, so
// that models that sample a region more densely do not pull the frame toward it).
Eigen::Vector3d region_mean(std::span<const float> xyz, std::span<const std::uint32_t> offsets,
                            std::uint32_t r) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::uint32_t i = offsets[r]; i < offsets[r + 1]; ++i) sum += point(xyz, i);
  return sum / double(offsets[r + 1] - offsets[r]);
}

}  // namespace

std::optional<Eigen::Isometry3d> palm_frame(std::span<const float> positions,
                                            std::span<const float> normals,
                                            std::span<const std::uint32_t> offsets,
                                            std::uint32_t fingertip_regions) {
  if (offsets.size() < 2) return std::nullopt;
  const std::uint32_t regions = std::uint32_t(offsets.size() - 1);
  if (fingertip_regions == 0 || fingertip_regions >= regions) return std::nullopt;
  if (positions.size() < 3 * std::size_t(offsets.back()) ||
      normals.size() < 3 * std::size_t(offsets.back()))
    return std::nullopt;
  for (std::uint32_t r = 0; r < regions; ++r)
    if (offsets[r + 1] <= offsets[r]) return std::nullopt;

  Eigen::Vector3d palm = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero(),
                  tips = Eigen::Vector3d::Zero();
  for (std::uint32_t r = fingertip_regions; r < regions; ++r) {
    palm += region_mean(positions, offsets, r);
    normal += region_mean(normals, offsets, r);
  }
  palm /= double(regions - fingertip_regions);
  for (std::uint32_t r = 0; r < fingertip_regions; ++r) tips += region_mean(positions, offsets, r);
  tips /= double(fingertip_regions);
  if (normal.norm() < 1e-9) return std::nullopt;
  // The plane that fits the palm regions best (each region weighted as one), its normal turned
  // the way the surface normals face: less sensitive to how densely a curved patch is sampled
  // than the normals' mean.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::uint32_t r = fingertip_regions; r < regions; ++r) {
    const double w = 1.0 / double(offsets[r + 1] - offsets[r]);
    for (std::uint32_t i = offsets[r]; i < offsets[r + 1]; ++i) {
      const Eigen::Vector3d d = point(positions, i) - palm;
      scatter += w * d * d.transpose();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d z = eigen.eigenvalues()[1] > 4 * eigen.eigenvalues()[0]
                          ? Eigen::Vector3d(eigen.eigenvectors().col(0))
                          : Eigen::Vector3d(normal.normalized());
  if (z.dot(normal) < 0) z = -z;
  const Eigen::Vector3d forward = tips - palm;
  const Eigen::Vector3d in_plane = forward - forward.dot(z) * z;
  // Fingertips within 5 degrees of the palm's normal give no direction along the palm.
  if (in_plane.norm() < 0.087 * forward.norm() || in_plane.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d x = in_plane.normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = palm;
  return T;
}

}  // namespace copvk
