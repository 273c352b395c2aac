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
#include "io/gltf_file.h"
#include "io/input_file.h"
#include "io/triangle_mesh.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

// Column-major 4x4, as glTF stores node matrices.
using Mat4 = std::array<double, 16>;

constexpr Mat4 kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

constexpr std::size_t kMaxNodeDepth = 256;  // levels of the node hierarchy

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
      r[col * 4 + row] = sum;
    }
  }
  return r;
}

// The node's local transform: its matrix, or translation * rotation * scale.
Mat4 local_transform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = node.matrix[i];
    return m;
  }
  double t[3] = {0, 0, 0}, s[3] = {1, 1, 1};
  double x = 0, y = 0, z = 0, w = 1;
  if (node.translation.size() == 3) {
    for (int i = 0; i < 3; ++i) t[i] = node.translation[i];
  }
  if (node.scale.size() == 3) {
    for (int i = 0; i < 3; ++i) s[i] = node.scale[i];
  }
  if (node.rotation.size() == 4) {
    x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
  }
  // Rotation matrix of the unit quaternion (x, y, z, w), columns scaled by s.
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
  Mat4 m{};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) m[col * 4 + row] = r[col * 3 + row] * s[col];
  }
  m[12] = t[0], m[13] = t[1], m[14] = t[2], m[15] = 1;
  return m;
}

// Bounds-checked access to the elements of one accessor.
class AccessorView {
 public:
  AccessorView(const fs::path& path, const tinygltf::Model& model, int accessor_index,
               const std::string& role)
      : path_(path), role_(role) {
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size())) {
      fail(std::to_string(accessor_index) + " does not exist (the file has " +
           std::to_string(model.accessors.size()) + " accessors)");
    }
    const tinygltf::Accessor& accessor = model.accessors[accessor_index];
    role_ = role + " accessor " + std::to_string(accessor_index);
    if (accessor.sparse.isSparse) fail("is sparse (sparse accessors are not supported)");
    if (accessor.bufferView < 0 ||
        accessor.bufferView >= static_cast<int>(model.bufferViews.size())) {
      fail("has no valid bufferView (expected an index below " +
           std::to_string(model.bufferViews.size()) + ")");
    }
    const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
      fail("uses bufferView " + std::to_string(accessor.bufferView) +
           " whose buffer does not exist");
    }
    const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
    count_ = accessor.count;
    component_type_ = accessor.componentType;
    type_ = accessor.type;
    const int element_size = tinygltf::GetComponentSizeInBytes(component_type_) *
                             tinygltf::GetNumComponentsInType(type_);
    if (element_size <= 0) fail("has an invalid componentType or type");
    element_size_ = static_cast<std::size_t>(element_size);
    const int stride = accessor.ByteStride(view);
    if (stride <= 0) fail("has an invalid byteStride");
    stride_ = static_cast<std::size_t>(stride);

    // The last element must end inside both the buffer view and the buffer.
    const std::size_t view_end = view.byteOffset + view.byteLength;
    if (view_end > data.size() || view_end < view.byteOffset) {
      fail("uses bufferView " + std::to_string(accessor.bufferView) + " which ends at byte " +
           std::to_string(view_end) + " but its buffer has " + std::to_string(data.size()) +
           " bytes");
    }
    // In this order no sum can wrap: a byteOffset or count near 2^64 fails here.
    if (count_ > 0) {
      const std::size_t room = view.byteLength;
      if (accessor.byteOffset > room || element_size_ > room - accessor.byteOffset ||
          count_ - 1 > (room - accessor.byteOffset - element_size_) / stride_) {
        fail("needs byteOffset " + std::to_string(accessor.byteOffset) + " + (count " +
             std::to_string(count_) + " - 1) x byteStride " + std::to_string(stride_) + " + " +
             std::to_string(element_size_) + " bytes but its bufferView has " +
             std::to_string(room));
      }
    }
    base_ = data.data() + view.byteOffset + accessor.byteOffset;
  }

  std::size_t count() const { return count_; }
  int component_type() const { return component_type_; }
  int type() const { return type_; }
  const unsigned char* element(std::size_t i) const { return base_ + i * stride_; }

  [[noreturn]] void fail(const std::string& what) const { fail_file(path_, role_ + " " + what); }

 private:
  const fs::path& path_;
  std::string role_;
  const unsigned char* base_ = nullptr;
  std::size_t count_ = 0, element_size_ = 0, stride_ = 0;
  int component_type_ = -1, type_ = -1;
};

std::uint32_t read_index(const AccessorView& indices, std::size_t i) {
  const unsigned char* p = indices.element(i);
  switch (indices.component_type()) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
  }
}

// The primitive's vertex order: its index accessor, or 0..count-1 when it has none.
std::vector<std::uint32_t> primitive_indices(const fs::path& path, const tinygltf::Model& model,
                                             const tinygltf::Primitive& primitive,
                                             std::size_t vertex_count, const std::string& role) {
  std::vector<std::uint32_t> order;
  if (primitive.indices < 0) {
    order.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) order[i] = static_cast<std::uint32_t>(i);
    return order;
  }
  AccessorView indices(path, model, primitive.indices, role + " index");
  const int ct = indices.component_type();
  if (indices.type() != TINYGLTF_TYPE_SCALAR || (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                                 ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                                 ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    indices.fail("must be SCALAR unsigned byte, short or int (componentType " + std::to_string(ct) +
                 ")");
  }
  // A triangle list needs 3 indices a face, a strip or fan about one: either way no more than
  // this many are read.
  if (indices.count() > 3 * kMaxMeshFaces)
    indices.fail("has " + std::to_string(indices.count()) + " elements, more than the " +
                 std::to_string(kMaxMeshFaces) +
                 " triangles copvk reads need (simplify the mesh first)");
  order.resize(indices.count());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = read_index(indices, i);
    if (order[i] >= vertex_count) {
      indices.fail("element " + std::to_string(i) + " is " + std::to_string(order[i]) +
                   ", out of range (the primitive has " + std::to_string(vertex_count) +
                   " vertices)");
    }
  }
  return order;
}

// Converts the vertex order of a triangle list, strip or fan into a triangle list.
std::vector<std::uint32_t> to_triangle_list(const fs::path& path,
                                            const std::vector<std::uint32_t>& v, int mode,
                                            const std::string& role) {
  std::vector<std::uint32_t> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (v.size() % 3 != 0) {
      fail_file(path, role + " has " + std::to_string(v.size()) +
                          " vertex indices (expected a multiple of 3 for triangles)");
    }
    return v;
  }
  if (v.size() < 3) return out;
  for (std::size_t i = 0; i + 2 < v.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // Odd triangles swap their last two vertices to keep a consistent winding.
      const std::size_t odd = i % 2;
      out.insert(out.end(), {v[i], v[i + 1 + odd], v[i + 2 - odd]});
    } else {  // TINYGLTF_MODE_TRIANGLE_FAN
      out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
  }
  return out;
}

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
