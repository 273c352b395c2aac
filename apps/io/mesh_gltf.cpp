// glTF 2.0 reader (.gltf with external or embedded buffers, and .glb): the triangle geometry of
// the default scene, with node transforms applied (except to skinned meshes, whose node
// transform glTF says to ignore: they load in their bind pose). Materials, textures and joints
// are ignored.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/errors.h"
#include "io/gltf_accessor.h"
#include "io/input_file.h"
#include "io/triangle_mesh.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxNodeDepth = 256;  // levels of the node hierarchy

class SceneCollector {
 public:
  SceneCollector(const fs::path& path, const tinygltf::Model& model,
                 std::vector<std::string>* warnings)
      : path_(path), model_(model), warnings_(warnings) {}

  TriangleMesh collect() {
    if (model_.scenes.empty()) {
      for (std::size_t m = 0; m < model_.meshes.size(); ++m)
        add_mesh(static_cast<int>(m), kIdentity);
    } else {
      const int scene_index = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (scene_index >= static_cast<int>(model_.scenes.size())) {
        fail_file(path_, "default scene " + std::to_string(scene_index) +
                             " does not exist (the file has " +
                             std::to_string(model_.scenes.size()) + " scenes)");
      }
      for (int node : model_.scenes[scene_index].nodes) add_node(node, kIdentity, 0);
    }
    if (mesh_.faces.empty()) {
      fail_file(path_,
                "no triangles found (expected a mesh primitive with mode 4, 5 or 6 "
                "reachable from the scene)");
    }
    return std::move(mesh_);
  }

 private:
  void add_node(int node_index, const Mat4& parent, std::size_t depth) {
    if (node_index < 0 || node_index >= static_cast<int>(model_.nodes.size())) {
      fail_file(path_, "node " + std::to_string(node_index) + " does not exist (the file has " +
                           std::to_string(model_.nodes.size()) + " nodes)");
    }
    // glTF 2.0 (3.5.3): the nodes form disjoint trees, so each is reached once. A node named
    // twice (a cycle, or a graph that doubles at every level) is refused the second time.
    if (reached_.empty()) reached_.assign(model_.nodes.size(), false);
    if (reached_[std::size_t(node_index)]) {
      fail_file(path_, "node " + std::to_string(node_index) +
                           " is reached twice from the scene (expected disjoint trees of nodes)");
    }
    reached_[std::size_t(node_index)] = true;
    if (depth >= kMaxNodeDepth) {
      fail_file(path_, "node " + std::to_string(node_index) + " lies " + std::to_string(depth) +
                           " levels deep (at most " + std::to_string(kMaxNodeDepth) +
                           " are accepted)");
    }
    const tinygltf::Node& node = model_.nodes[node_index];
    const Mat4 world = multiply(parent, local_transform(node));
    // glTF 2.0 (3.7.3.3): a skinned mesh's node transform is ignored; its stored positions are
    // the bind pose, placed by the joints, which copvk does not pose.
    if (node.mesh >= 0) add_mesh(node.mesh, node.skin >= 0 ? kIdentity : world);
    for (int child : node.children) add_node(child, world, depth + 1);
  }

  void add_mesh(int mesh_index, const Mat4& world) {
    if (mesh_index >= static_cast<int>(model_.meshes.size())) {
      fail_file(path_, "mesh " + std::to_string(mesh_index) + " does not exist (the file has " +
                           std::to_string(model_.meshes.size()) + " meshes)");
    }
    const tinygltf::Mesh& mesh = model_.meshes[mesh_index];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      add_primitive(mesh.primitives[p],
                    "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p),
                    world);
    }
  }

  void add_primitive(const tinygltf::Primitive& primitive, const std::string& role,
                     const Mat4& world) {
    const int mode = primitive.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warn(role + " has mode " + std::to_string(mode) + " (not triangles); skipped");
      return;
    }
    auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) {
      warn(role + " has no POSITION attribute; skipped");
      return;
    }
    AccessorView positions(path_, model_, position->second, role + " POSITION");
    if (positions.type() != TINYGLTF_TYPE_VEC3 ||
        positions.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      positions.fail("must be VEC3 of float (quantised positions are not supported)");
    }

    const std::size_t first = mesh_.vertex_count();
    if (positions.count() > kMaxMeshVertices - first) {
      fail_file(path_, "more than " + std::to_string(kMaxMeshVertices) +
                           " vertices (the most copvk reads; simplify the mesh first)");
    }
    for (std::size_t i = 0; i < positions.count(); ++i) {
      float p[3];
      std::memcpy(p, positions.element(i), sizeof p);
      for (int row = 0; row < 3; ++row) {
        const double v =
            world[row] * p[0] + world[4 + row] * p[1] + world[8 + row] * p[2] + world[12 + row];
        if (!std::isfinite(v)) {
          positions.fail("element " + std::to_string(i) +
                         " is not finite after the node transform (expected finite positions)");
        }
        mesh_.vertices.push_back(static_cast<float>(v));
      }
    }

    const std::vector<std::uint32_t> order =
        primitive_indices(path_, model_, primitive, positions.count(), role);
    const std::vector<std::uint32_t> triangles = to_triangle_list(path_, order, mode, role);
    if (triangles.size() / 3 > kMaxMeshFaces - mesh_.face_count()) {
      fail_file(path_, "more than " + std::to_string(kMaxMeshFaces) +
                           " triangles (the most copvk reads; simplify the mesh first)");
    }
    for (std::uint32_t index : triangles)
      mesh_.faces.push_back(static_cast<std::uint32_t>(first) + index);
  }

  void warn(const std::string& message) {
    if (warnings_) warnings_->push_back(path_.string() + ": " + message);
  }

  const fs::path& path_;
  const tinygltf::Model& model_;
  std::vector<std::string>* warnings_;
  std::vector<bool> reached_;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh load_gltf(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  const tinygltf::Model model = read_gltf_model(path, warnings);
  return SceneCollector(path, model, warnings).collect();
}

}  // namespace copvk::io
