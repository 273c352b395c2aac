#pragma once
// What a compute shader's SPIR-V says it binds: descriptor set 0's bindings and their kinds,
// the size of its push-constant block and its specialization constants. ComputePipeline lays
// its descriptors out from this, so that the C++ side cannot drift from the GLSL.
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

enum class BindingKind { StorageBuffer, UniformBuffer, UniformTexelBuffer };
// The numeric type a texel buffer reads (samplerBuffer, usamplerBuffer, isamplerBuffer).
enum class TexelType { None, Float, Int, Uint };

struct ShaderBinding {
  std::uint32_t binding = 0;
  BindingKind kind = BindingKind::StorageBuffer;
  TexelType texel = TexelType::None;
};

struct ShaderInterface {
  std::vector<ShaderBinding> bindings;  // set 0, by binding number
  std::uint32_t push_constant_bytes = 0;
  std::uint32_t specialization_constants = 0;  // the largest constant_id + 1
};

// Reads the module's declarations. Throws copvk::Error (Device, "internal: ...") for a module
// it cannot read, or one that binds outside set 0 or binds what the engine never does (images,
// samplers, storage texel buffers).
ShaderInterface shader_interface(std::span<const std::uint32_t> spirv);

}  // namespace copvk
