#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "copvk/engine/context.h"
#include "shader_interface.h"

namespace copvk {

// The view format of each binding the shader reads as a texel buffer. lavapipe fetches texels
// far faster than it loads storage buffers at offsets that differ per lane, so read-only data
// with such offsets goes through texel views; the shader says which bindings those are and of
// which numeric type, the C++ side the components.
using TexelFormats = std::map<std::uint32_t, VkFormat>;

// A compute pipeline laid out from its shader's SPIR-V (shader_interface.h): descriptor set 0
// with the shader's bindings, its push constants, and uint32 specialization constants numbered
// 0..n-1 in order. `push_constant_bytes` (the C++ struct's size) and `texels` must agree with
// the shader; a mismatch throws copvk::Error (Device, "internal: ...") naming both.
VkDescriptorType descriptor_type(BindingKind kind);

class ComputePipeline {
 public:
  ComputePipeline(const Context& context, const std::string& shader_name,
                  std::uint32_t push_constant_bytes,
                  const std::vector<std::uint32_t>& specialization = {},
                  const TexelFormats& texels = {});
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  std::uint32_t bindings() const { return std::uint32_t(interface_.bindings.size()); }
  BindingKind kind(std::uint32_t binding) const { return interface_.bindings.at(binding).kind; }
  // The texel format binding i is read with, or VK_FORMAT_UNDEFINED for other bindings.
  VkFormat texel_format(std::uint32_t binding) const;
  std::uint32_t push_constant_bytes() const { return push_bytes_; }
  const std::string& name() const { return name_; }

 private:
  void release();

  const Context& context_;
  std::string name_;
  ShaderInterface interface_;
  std::uint32_t push_bytes_;
  TexelFormats texels_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace copvk
