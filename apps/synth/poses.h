#pragma once
// Rigid-pose helpers of the generator's motion.
#include <Eigen/Geometry>
#include <span>
#include <vector>

namespace copvk::synth {

using Pose = Eigen::Isometry3d;

// Minimum-jerk ease from 0 to 1 (zero velocity and acceleration at both ends).
inline double ease(double u) {
  u = u < 0 ? 0 : (u > 1 ? 1 : u);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

// Where u falls in [a, b], as 0..1.
inline double phase(double u, double a, double b) {
  return u <= a ? 0 : (u >= b ? 1 : (u - a) / (b - a));
}

inline Pose blend(const Pose& a, const Pose& b, double s) {
  Pose out = Pose::Identity();
  out.linear() =
      Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  out.translation() = (1 - s) * a.translation() + s * b.translation();
  return out;
}

inline Pose rotation_about(const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
                           double angle) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = point - p.linear() * point;
  return p;
}

inline Pose translation(const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

// Appends T * p for each xyz point p of `vertices`.
inline void append_transformed(std::vector<double>& out, std::span<const double> vertices,
                               const Pose& T) {
  for (std::size_t i = 0; i + 2 < vertices.size(); i += 3) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(vertices[i], vertices[i + 1], vertices[i + 2]);
    out.insert(out.end(), {p.x(), p.y(), p.z()});
  }
}

}  // namespace copvk::synth
