#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "copvk/engine/context.h"

namespace copvk {

// A compute pipeline whose descriptor set 0 holds `storage_buffers` storage buffers at bindings
// 0..n-1, with `push_constant_bytes` of push constants and uint32 specialization constants
// numbered 0..n-1 in order.
class ComputePipeline {
 public:
  ComputePipeline(const Context& context, const std::string& shader_name,
                  std::uint32_t storage_buffers, std::uint32_t push_constant_bytes,
                  const std::vector<std::uint32_t>& specialization = {},
                  std::uint32_t texel_bindings = 0);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  std::uint32_t storage_buffers() const { return storage_buffers_; }
  // Bit i set: binding i is a uniform texel buffer (rgba32f) instead of a storage buffer.
  std::uint32_t texel_bindings() const { return texel_bindings_; }
  std::uint32_t push_constant_bytes() const { return push_bytes_; }
  const std::string& name() const { return name_; }

 private:
  void release();

  const Context& context_;
  std::string name_;
  std::uint32_t storage_buffers_;
  std::uint32_t push_bytes_;
  std::uint32_t texel_bindings_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace copvk
