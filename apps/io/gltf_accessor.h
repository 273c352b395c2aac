#pragma once
// Pieces of glTF 2.0 shared by copvk's readers: node transforms, bounds-checked accessors, and a
// primitive's triangles. Every failure names the file and the accessor.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/errors.h"
#include "io/gltf_file.h"

namespace copvk::io {

// Column-major 4x4, as glTF stores node matrices.
using Mat4 = std::array<double, 16>;

inline constexpr Mat4 kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b);

// The node's local transform: its matrix, or translation * rotation * scale.
Mat4 local_transform(const tinygltf::Node& node);

// Bounds-checked access to the elements of one accessor.
class AccessorView {
 public:
  AccessorView(const std::filesystem::path& path, const tinygltf::Model& model, int accessor_index,
               const std::string& role);

  std::size_t count() const { return count_; }
  int component_type() const { return component_type_; }
  int type() const { return type_; }
  const unsigned char* element(std::size_t i) const { return base_ + i * stride_; }

  [[noreturn]] void fail(const std::string& what) const { fail_file(path_, role_ + " " + what); }

 private:
  const std::filesystem::path& path_;
  std::string role_;
  const unsigned char* base_ = nullptr;
  std::size_t count_ = 0, element_size_ = 0, stride_ = 0;
  int component_type_ = -1, type_ = -1;
};

// Component `component` of element i of an accessor of unsigned byte, short or int (the caller
// checks which).
std::uint32_t unsigned_component(const AccessorView& view, std::size_t i, int component);

// The primitive's vertex order: its index accessor, or 0..count-1 when it has none.
std::vector<std::uint32_t> primitive_indices(const std::filesystem::path& path,
                                             const tinygltf::Model& model,
                                             const tinygltf::Primitive& primitive,
                                             std::size_t vertex_count, const std::string& role);

// Converts the vertex order of a triangle list, strip or fan into a triangle list.
std::vector<std::uint32_t> to_triangle_list(const std::filesystem::path& path,
                                            const std::vector<std::uint32_t>& v, int mode,
                                            const std::string& role);

}  // namespace copvk::io
