#pragma once
// scene.glb: the reconstruction as an animated glTF 2.0 binary that opens in Blender or any
// glTF viewer: the object mesh moved by its per-frame world pose (translation, rotation and
// scale channels), and the hand mesh of each frame in world coordinates, shown only at its
// frame (a step animation of its scale).
#include <filesystem>
#include <vector>

#include "hit/bundle.h"

namespace copvk::results {

struct SceneFrame {
  double time_s = 0;  // strictly increasing
  hit::Matrix4 T_world_from_object{};
  double scale = 1;
  std::vector<float> hand_vertices;  // V x 3, world frame, metres; empty: no hand this frame
};

struct SceneMesh {
  std::vector<float> vertices;  // x y z, metres (object: object frame)
  std::vector<std::uint32_t> faces;
};

void write_scene_glb(const std::filesystem::path& file, const SceneMesh& object,
                     const std::vector<std::uint32_t>& hand_faces,
                     const std::vector<SceneFrame>& frames);

}  // namespace copvk::results
