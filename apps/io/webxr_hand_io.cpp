#include "io/webxr_hand_io.h"

#include <cmath>
#include <cstring>
#include <map>

#include "io/errors.h"
#include "io/gltf_accessor.h"
#include "io/triangle_mesh.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, WebXrHandModel::kJoints> kJointNames = {
    "wrist",
    "thumb-metacarpal",
    "thumb-phalanx-proximal",
    "thumb-phalanx-distal",
    "thumb-tip",
    "index-finger-metacarpal",
    "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate",
    "index-finger-phalanx-distal",
    "index-finger-tip",
    "middle-finger-metacarpal",
    "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate",
    "middle-finger-phalanx-distal",
    "middle-finger-tip",
    "ring-finger-metacarpal",
    "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate",
    "ring-finger-phalanx-distal",
    "ring-finger-tip",
    "pinky-finger-metacarpal",
    "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate",
    "pinky-finger-phalanx-distal",
    "pinky-finger-tip"};

constexpr std::size_t kMaxNodeDepth = 256;

std::array<double, 16> row_major(const Mat4& column_major) {
  std::array<double, 16> out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[std::size_t(4 * r + c)] = column_major[std::size_t(4 * c + r)];
  return out;
}

// Every node's transform in the scene's frame (its ancestors' transforms composed with its own).
std::vector<Mat4> global_transforms(const fs::path& path, const tinygltf::Model& model) {
  const std::size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (int child : model.nodes[i].children) {
      if (child < 0 || std::size_t(child) >= n || parent[std::size_t(child)] >= 0)
        fail_file(path, "node " + std::to_string(i) + " names child " + std::to_string(child) +
                            " (expected an existing node with one parent)");
      parent[std::size_t(child)] = int(i);
    }
  std::vector<Mat4> global(n);
  for (std::size_t i = 0; i < n; ++i) {
    Mat4 m = local_transform(model.nodes[i]);
    std::size_t depth = 0;
    for (int p = parent[i]; p >= 0; p = parent[std::size_t(p)]) {
      if (++depth > kMaxNodeDepth)
        fail_file(path, "node " + std::to_string(i) + " lies more than " +
                            std::to_string(kMaxNodeDepth) + " levels deep (or in a cycle)");
      m = multiply(local_transform(model.nodes[std::size_t(p)]), m);
    }
    global[i] = m;
  }
  return global;
}

// Per skin joint, its WebXR joint number.
std::vector<int> webxr_numbers(const fs::path& path, const tinygltf::Model& model,
                               const tinygltf::Skin& skin) {
  std::vector<int> number(skin.joints.size(), -1);
  for (int j = 0; j < WebXrHandModel::kJoints; ++j) {
    bool found = false;
    for (std::size_t k = 0; k < skin.joints.size() && !found; ++k) {
      const int node = skin.joints[k];
      if (node < 0 || std::size_t(node) >= model.nodes.size())
        fail_file(path, "skin joint " + std::to_string(k) + " names node " + std::to_string(node) +
                            ", which does not exist");
      if (model.nodes[std::size_t(node)].name == kJointNames[std::size_t(j)]) {
        number[k] = j;
        found = true;
      }
    }
    if (!found)
      fail_file(path, std::string("the skin has no joint named \"") + kJointNames[std::size_t(j)] +
                          "\" (expected the 25 joints of WebXR Hand Input)");
  }
  return number;
}

double weight_component(const AccessorView& weights, std::size_t i, int k) {
  switch (weights.component_type()) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float w;
      std::memcpy(&w, weights.element(i) + 4 * k, sizeof w);
      return w;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return unsigned_component(weights, i, k) / 255.0;
    default:
      return unsigned_component(weights, i, k) / 65535.0;
  }
}

struct Skinned {
  std::array<float, 3> position;
  std::array<std::uint32_t, 4> joints;
  std::array<double, 4> weights;
};

// One primitive's skinned vertices (joint numbers WebXR's) and triangles.
void read_primitive(const fs::path& path, const tinygltf::Model& model,
                    const tinygltf::Primitive& primitive, const std::string& role,
                    const std::vector<int>& numbers, std::vector<Skinned>& vertices,
                    std::vector<std::uint32_t>& triangles) {
  const auto attribute = [&](const char* name) {
    const auto it = primitive.attributes.find(name);
    if (it == primitive.attributes.end())
      fail_file(path, role + " has no " + name + " attribute (expected a skinned hand)");
    return AccessorView(path, model, it->second, role + " " + name);
  };
  const AccessorView positions = attribute("POSITION"), joints = attribute("JOINTS_0"),
                     weights = attribute("WEIGHTS_0");
  if (positions.type() != TINYGLTF_TYPE_VEC3 ||
      positions.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT)
    positions.fail("must be VEC3 of float");
  if (joints.type() != TINYGLTF_TYPE_VEC4 ||
      (joints.component_type() != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
       joints.component_type() != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT))
    joints.fail("must be VEC4 of unsigned byte or short");
  if (weights.type() != TINYGLTF_TYPE_VEC4 ||
      (weights.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT &&
       weights.component_type() != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
       weights.component_type() != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT))
    weights.fail("must be VEC4 of float, or of normalised unsigned byte or short");
  if (joints.count() != positions.count() || weights.count() != positions.count())
    joints.fail("and WEIGHTS_0 must have one element per position (" +
                std::to_string(positions.count()) + ")");
  if (positions.count() > kMaxMeshVertices - vertices.size())
    positions.fail("has more than the " + std::to_string(kMaxMeshVertices) +
                   " vertices copvk reads");
  const std::uint32_t first = std::uint32_t(vertices.size());
  for (std::size_t i = 0; i < positions.count(); ++i) {
    Skinned s{};
    std::memcpy(s.position.data(), positions.element(i), sizeof s.position);
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const double w = weight_component(weights, i, k);
      const std::uint32_t j = unsigned_component(joints, i, k);
      if (!std::isfinite(w) || w < 0)
        weights.fail("element " + std::to_string(i) + " is negative or not finite");
      if (w > 0 && (j >= numbers.size() || numbers[j] < 0))
        joints.fail("element " + std::to_string(i) + " binds joint " + std::to_string(j) +
                    ", which is not one of WebXR's 25");
      s.joints[std::size_t(k)] = w > 0 ? std::uint32_t(numbers[j]) : 0;
      s.weights[std::size_t(k)] = w;
      sum += w;
    }
    for (float p : s.position)
      if (!std::isfinite(p)) positions.fail("element " + std::to_string(i) + " is not finite");
    if (!(sum > 0)) weights.fail("element " + std::to_string(i) + " has no weight");
    for (double& w : s.weights) w /= sum;
    vertices.push_back(s);
  }
  const std::vector<std::uint32_t> order =
      primitive_indices(path, model, primitive, positions.count(), role);
  for (std::uint32_t v : to_triangle_list(path, order, primitive.mode, role))
    triangles.push_back(first + v);
}

}  // namespace

WebXrHandModel load_webxr_hand(const fs::path& path) {
  const tinygltf::Model model = read_gltf_model(path, nullptr);
  int skinned = -1;
  for (std::size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].mesh >= 0 && model.nodes[i].skin >= 0) {
      if (skinned >= 0) fail_file(path, "more than one skinned mesh (expected one hand)");
      skinned = int(i);
    }
  if (skinned < 0) fail_file(path, "no skinned mesh (expected a hand with a skin of 25 joints)");
  const tinygltf::Node& node = model.nodes[std::size_t(skinned)];
  if (node.skin >= int(model.skins.size()) || node.mesh >= int(model.meshes.size()))
    fail_file(path,
              "node " + std::to_string(skinned) + " names a skin or mesh that does not exist");
  const tinygltf::Skin& skin = model.skins[std::size_t(node.skin)];
  const std::vector<int> numbers = webxr_numbers(path, model, skin);
  const std::vector<Mat4> global = global_transforms(path, model);

  WebXrHandModel hand;
  std::vector<Mat4> inverse_bind(skin.joints.size(), kIdentity);
  if (skin.inverseBindMatrices >= 0) {
    const AccessorView ibm(path, model, skin.inverseBindMatrices, "skin inverseBindMatrices");
    if (ibm.type() != TINYGLTF_TYPE_MAT4 || ibm.component_type() != TINYGLTF_COMPONENT_TYPE_FLOAT ||
        ibm.count() < skin.joints.size())
      ibm.fail("must be MAT4 of float, one per joint (" + std::to_string(skin.joints.size()) + ")");
    for (std::size_t k = 0; k < skin.joints.size(); ++k) {
      float m[16];
      std::memcpy(m, ibm.element(k), sizeof m);
      for (int i = 0; i < 16; ++i) {
        if (!std::isfinite(m[i])) ibm.fail("element " + std::to_string(k) + " is not finite");
        inverse_bind[k][std::size_t(i)] = m[i];
      }
    }
  }
  for (std::size_t k = 0; k < skin.joints.size(); ++k)
    if (const int j = numbers[k]; j >= 0) {
      hand.rest[std::size_t(j)] = row_major(global[std::size_t(skin.joints[k])]);
      hand.inverse_bind[std::size_t(j)] = row_major(inverse_bind[k]);
    }

  std::vector<Skinned> vertices;
  std::vector<std::uint32_t> triangles;
  const tinygltf::Mesh& mesh = model.meshes[std::size_t(node.mesh)];
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
    read_primitive(path, model, mesh.primitives[p],
                   "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p), numbers,
                   vertices, triangles);
  if (triangles.empty()) fail_file(path, "the hand has no triangles");

  std::map<std::array<float, 3>, std::uint32_t> welded;
  std::vector<std::uint32_t> index(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const auto [it, fresh] = welded.emplace(vertices[v].position, std::uint32_t(welded.size()));
    index[v] = it->second;
    if (!fresh) continue;
    for (float p : vertices[v].position) hand.mesh_vertices.push_back(p);
    hand.skin_joints.push_back(vertices[v].joints);
    hand.skin_weights.push_back(vertices[v].weights);
  }
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const std::uint32_t a = index[triangles[t]], b = index[triangles[t + 1]],
                        c = index[triangles[t + 2]];
    if (a != b && b != c && c != a)
      hand.mesh_triangles.insert(hand.mesh_triangles.end(), {a, b, c});
  }
  hand.right_hand = webxr_mesh_is_right_hand(hand);
  return hand;
}

}  // namespace copvk::io
