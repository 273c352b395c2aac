#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "copvk/engine/context.h"

namespace copvk {

// Bindings read as uniform texel buffers, with their formats; every other binding is a storage
// buffer. lavapipe fetches texels far faster than it loads storage buffers at offsets that differ
// per lane, so read-only data with such offsets goes through texel views.
using TexelBindings = std::map<std::uint32_t, VkFormat>;

// Bindings read as uniform buffers. lavapipe loads a uniform buffer at an offset it can prove the
// same for every lane (built from constants and push constants only) once per subgroup; texel
// fetches and storage loads cost a load per lane.
using UniformBindings = std::set<std::uint32_t>;

// A compute pipeline whose descriptor set 0 holds `bindings` buffers at bindings 0..n-1, with
// `push_constant_bytes` of push constants and uint32 specialization constants numbered 0..n-1
// in order.
class ComputePipeline {
 public:
  ComputePipeline(const Context& context, const std::string& shader_name, std::uint32_t bindings,
                  std::uint32_t push_constant_bytes,
                  const std::vector<std::uint32_t>& specialization = {},
                  const TexelBindings& texels = {}, const UniformBindings& uniforms = {});
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  std::uint32_t bindings() const { return bindings_; }
  // The texel format binding i is read with, or VK_FORMAT_UNDEFINED for a storage buffer.
  VkFormat texel_format(std::uint32_t binding) const;
  bool is_uniform(std::uint32_t binding) const { return uniforms_.count(binding) > 0; }
  std::uint32_t push_constant_bytes() const { return push_bytes_; }
  const std::string& name() const { return name_; }

 private:
  void release();

  const Context& context_;
  std::string name_;
  std::uint32_t bindings_;
  std::uint32_t push_bytes_;
  TexelBindings texels_;
  UniformBindings uniforms_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace copvk
