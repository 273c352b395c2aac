#pragma once
// The sample's UmeTrack hands posed in the world, and their in-contact sets with an object
// (the 1 cm rule of docs/method.md, "Metrics"; copvk/optim/metrics/contact_metrics.h).
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "copvk/optim/hands/hand_mesh.h"
#include "copvk/optim/metrics/contact_metrics.h"
#include "hot3d/sample.h"
#include "io/triangle_mesh.h"

namespace copvk::hot3d {

// Per frame, [left, right]: the hand mesh in the world frame, or nullopt where the trajectory
// has no pose for that side.
using WorldHands = std::vector<std::array<std::optional<HandMesh>, 2>>;
WorldHands pose_hands(const Hot3dSample& sample);

// Per side ("left", "right"), per frame: the hand vertices within 1 cm of `mesh` (metres, its
// own frame) posed by T_world_from_object[t]; empty where the hand is absent.
std::map<std::string, std::vector<ContactSet>> hand_contacts(
    const io::TriangleMesh& mesh, const std::vector<Matrix4>& T_world_from_object,
    const WorldHands& hands);

}  // namespace copvk::hot3d
