#include "support/copvk_hand_fixture.h"

#include <Eigen/Geometry>

#include "support/mesh_intersection.h"

namespace copvk::test {

const CopvkHandModel& right_hand() {
  static const CopvkHandModel model = make_copvk_hand(HandSide::Right);
  return model;
}

const CopvkHandModel& left_hand() {
  static const CopvkHandModel model = make_copvk_hand(HandSide::Left);
  return model;
}

HandMesh rest_mesh(const CopvkHandModel& model) {
  return pose_copvk_hand(model, std::vector<double>(45, 0.0));
}

std::vector<double> random_pose(const CopvkHandModel& model, std::mt19937& rng, double fraction) {
  std::vector<double> theta(45);
  for (int i = 0; i < 45; ++i) {
    std::uniform_real_distribution<double> u(fraction * model.theta_min[i],
                                             fraction * model.theta_max[i]);
    theta[i] = u(rng);
  }
  return theta;
}

Eigen::Vector3d point(std::span<const double> xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

Eigen::Vector3d normal(const HandMesh& mesh, std::size_t i) {
  return {mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]};
}

double signed_volume(std::span<const double> xyz, std::span<const std::uint32_t> faces) {
  double six_v = 0;
  for (std::size_t f = 0; f < faces.size() / 3; ++f) {
    const Triangle t = triangle(xyz, faces, f);
    six_v += t[0].dot(t[1].cross(t[2]));
  }
  return six_v / 6;
}

}  // namespace copvk::test
