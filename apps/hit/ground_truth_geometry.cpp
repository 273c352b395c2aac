#include "hit/ground_truth_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "cop/eigen_pose.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

MeshDistance ground_truth_surface(const Bundle& b) {
  const auto& gt = b.ground_truth;
  const io::TriangleMesh mesh =
      io::load_mesh(gt && gt->object_mesh ? *gt->object_mesh : b.object.mesh);
  std::vector<double> metres(mesh.vertices.begin(), mesh.vertices.end());
  for (double& v : metres) v *= b.object.metres_per_unit;
  return MeshDistance(metres, mesh.faces);
}

std::optional<std::vector<double>> hand_in_object(const Bundle& b, const GroundTruthHand& hand,
                                                  std::size_t t) {
  const GroundTruth& gt = *b.ground_truth;
  if (gt.T_world_from_object.empty()) return std::nullopt;
  const auto& wo = gt.T_world_from_object[t];
  const auto& wc = !gt.T_world_from_camera.empty() && gt.T_world_from_camera[t]
                       ? gt.T_world_from_camera[t]
                       : b.frames[t].T_world_from_camera;
  if (!wo || !wc) return std::nullopt;
  const Eigen::Isometry3d object_from_camera = cop::isometry(*wo).inverse() * cop::isometry(*wc);
  const std::size_t per_frame = hand.vertex_count * 3;
  std::vector<double> out(per_frame);
  for (std::size_t i = 0; i < per_frame; i += 3) {
    const float* p = &hand.vertices[t * per_frame + i];
    const Eigen::Vector3d q = object_from_camera * Eigen::Vector3d(p[0], p[1], p[2]);
    std::copy_n(q.data(), 3, out.begin() + std::ptrdiff_t(i));
  }
  return out;
}

}  // namespace copvk::hit
