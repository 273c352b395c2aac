#include "hot3d/hand_contacts.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "cop/eigen_pose.h"
#include "copvk/optim/geometry/mesh_distance.h"
#include "copvk/optim/hands/umetrack_hand.h"

namespace copvk::hot3d {

WorldHands pose_hands(const Hot3dSample& sample) {
  WorldHands out(sample.hands.size());
  for (std::size_t t = 0; t < sample.hands.size(); ++t)
    for (const auto& [right, pose] : sample.hands[t].hands)
      out[t][right ? 1 : 0] =
          umetrack_hand_mesh(sample.hand_model, pose.joint_angles, pose.T_world_from_wrist, right);
  return out;
}

std::map<std::string, std::vector<ContactSet>> hand_contacts(
    const io::TriangleMesh& mesh, const std::vector<Matrix4>& T_world_from_object,
    const WorldHands& hands) {
  const std::vector<double> vertices(mesh.vertices.begin(), mesh.vertices.end());
  const MeshDistance surface(vertices, mesh.faces);
  std::map<std::string, std::vector<ContactSet>> out;
  for (int s = 0; s < 2; ++s) {
    std::vector<ContactSet>& sets = out[s == 0 ? "left" : "right"];
    for (std::size_t t = 0; t < hands.size(); ++t) {
      if (!hands[t][s]) {
        sets.emplace_back();
        continue;
      }
      const Eigen::Isometry3d object_from_world = cop::isometry(T_world_from_object[t]).inverse();
      std::vector<double> in_object = hands[t][s]->vertices;
      for (std::size_t i = 0; i < in_object.size(); i += 3) {
        const Eigen::Vector3d p =
            object_from_world * Eigen::Vector3d(in_object[i], in_object[i + 1], in_object[i + 2]);
        std::copy_n(p.data(), 3, in_object.begin() + std::ptrdiff_t(i));
      }
      sets.push_back(contact_set(surface, in_object));
    }
  }
  return out;
}

}  // namespace copvk::hot3d
