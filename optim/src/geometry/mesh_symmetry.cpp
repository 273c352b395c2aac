#include "copvk/optim/geometry/mesh_symmetry.h"

#include <Eigen/Geometry>
#include <numbers>

#include "copvk/optim/geometry/mesh_distance.h"

namespace copvk {

DetectedSymmetry detect_vertical_symmetry(std::span<const double> vertices,
                                          std::span<const std::uint32_t> faces, double tolerance) {
  DetectedSymmetry out;
  const std::size_t n = vertices.size() / 3;
  if (n == 0 || faces.empty()) return out;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  out.axis_point = Eigen::Vector3d((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, 0);
  const double reach = tolerance * (hi - lo).norm();
  const MeshDistance surface(vertices, faces);
  const auto maps_onto_itself = [&](double degrees) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(degrees * std::numbers::pi / 180, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
      if (surface.unsigned_distance(out.axis_point + R * (p - out.axis_point)) > reach)
        return false;
    }
    return true;
  };
  if (!maps_onto_itself(180)) return out;
  out.kind = VerticalSymmetry::HalfTurn;
  for (double degrees : {7.0, 31.0, 90.0, 163.0})
    if (!maps_onto_itself(degrees)) return out;
  out.kind = VerticalSymmetry::Continuous;
  return out;
}

}  // namespace copvk
