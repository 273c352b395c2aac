#include "io/gltf_accessor.h"

#include <cstring>

#include "io/errors.h"
#include "io/triangle_mesh.h"

namespace copvk::io {
namespace fs = std::filesystem;

std::uint32_t unsigned_component(const AccessorView& view, std::size_t i, int component) {
  const int size = tinygltf::GetComponentSizeInBytes(view.component_type());
  const unsigned char* p = view.element(i) + std::size_t(component * size);
  switch (view.component_type()) {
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

AccessorView::AccessorView(const fs::path& path, const tinygltf::Model& model, int accessor_index,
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
    fail("uses bufferView " + std::to_string(accessor.bufferView) + " whose buffer does not exist");
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  count_ = accessor.count;
  component_type_ = accessor.componentType;
  type_ = accessor.type;
  const int element_size =
      tinygltf::GetComponentSizeInBytes(component_type_) * tinygltf::GetNumComponentsInType(type_);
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
           std::to_string(element_size_) + " bytes but its bufferView has " + std::to_string(room));
    }
  }
  base_ = data.data() + view.byteOffset + accessor.byteOffset;
}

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
    order[i] = unsigned_component(indices, i, 0);
    if (order[i] >= vertex_count) {
      indices.fail("element " + std::to_string(i) + " is " + std::to_string(order[i]) +
                   ", out of range (the primitive has " + std::to_string(vertex_count) +
                   " vertices)");
    }
  }
  return order;
}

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

}  // namespace copvk::io
