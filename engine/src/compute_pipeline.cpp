#include "compute_pipeline.h"

#include "copvk/engine/error.h"
#include "shader_registry.h"

namespace copvk {
namespace {

bool is_texel(BindingKind kind) { return kind == BindingKind::UniformTexelBuffer; }

TexelType numeric_type(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return TexelType::Float;
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32G32_UINT:
    case VK_FORMAT_R32G32B32A32_UINT:
      return TexelType::Uint;
    case VK_FORMAT_R32_SINT:
    case VK_FORMAT_R32G32_SINT:
    case VK_FORMAT_R32G32B32A32_SINT:
      return TexelType::Int;
    default:
      return TexelType::None;
  }
}

// Throws unless the C++ side's push-constant size, specialization constants and texel formats
// agree with what the shader declares.
void check_agreement(const std::string& name, const ShaderInterface& shader,
                     std::uint32_t push_bytes, std::size_t constants, const TexelFormats& texels) {
  const std::string at = "internal: shader " + name + ": ";
  if (shader.push_constant_bytes != push_bytes)
    fail_device(at + "declares " + std::to_string(shader.push_constant_bytes) +
                " bytes of push constants; the C++ side passes " + std::to_string(push_bytes));
  if (shader.specialization_constants > constants)
    fail_device(at + "declares " + std::to_string(shader.specialization_constants) +
                " specialization constants; the C++ side gives " + std::to_string(constants));
  for (const ShaderBinding& b : shader.bindings) {
    const auto it = texels.find(b.binding);
    if (is_texel(b.kind) && it == texels.end())
      fail_device(at + "binding " + std::to_string(b.binding) +
                  " is a texel buffer; the C++ side gives it no format");
    if (!is_texel(b.kind) && it != texels.end())
      fail_device(at + "binding " + std::to_string(b.binding) +
                  " is not a texel buffer; the C++ side gives it a format");
    if (is_texel(b.kind) && numeric_type(it->second) != b.texel)
      fail_device(at + "binding " + std::to_string(b.binding) +
                  " reads texels of another numeric type than the C++ side's format");
  }
  for (const auto& [binding, format] : texels)
    if (binding >= shader.bindings.size())
      fail_device(at + "has no binding " + std::to_string(binding) +
                  ", which the C++ side gives a texel format");
}

}  // namespace

VkDescriptorType descriptor_type(BindingKind kind) {
  switch (kind) {
    case BindingKind::StorageBuffer:
      return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case BindingKind::UniformBuffer:
      return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    case BindingKind::UniformTexelBuffer:
      return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

ComputePipeline::ComputePipeline(const Context& context, const std::string& shader_name,
                                 std::uint32_t push_constant_bytes,
                                 const std::vector<std::uint32_t>& specialization,
                                 const TexelFormats& texels)
    : context_(context),
      name_(shader_name),
      interface_(shader_interface(shaders::spirv(shader_name))),
      push_bytes_(push_constant_bytes),
      texels_(texels) {
  check_agreement(shader_name, interface_, push_constant_bytes, specialization.size(), texels);
  const auto& vk = context.vk();
  const VkDevice device = context.device();
  const auto words = shaders::spirv(shader_name);

  const std::uint32_t bindings = this->bindings();
  std::vector<VkDescriptorSetLayoutBinding> layout_bindings(bindings);
  for (std::uint32_t i = 0; i < bindings; ++i) {
    layout_bindings[i].binding = i;
    layout_bindings[i].descriptorType = descriptor_type(kind(i));
    layout_bindings[i].descriptorCount = 1;
    layout_bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = bindings;
  set_info.pBindings = layout_bindings.data();
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    check_vk(vk.vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout_),
             "vkCreateDescriptorSetLayout");
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    check_vk(vk.vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_),
             "vkCreatePipelineLayout");

    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = words.size() * sizeof(std::uint32_t);
    module_info.pCode = words.data();
    check_vk(vk.vkCreateShaderModule(device, &module_info, nullptr, &module),
             "vkCreateShaderModule");

    std::vector<VkSpecializationMapEntry> entries(specialization.size());
    for (std::uint32_t i = 0; i < specialization.size(); ++i)
      entries[i] = {i, static_cast<std::uint32_t>(i * sizeof(std::uint32_t)),
                    sizeof(std::uint32_t)};
    VkSpecializationInfo spec{};
    spec.mapEntryCount = static_cast<std::uint32_t>(entries.size());
    spec.pMapEntries = entries.data();
    spec.dataSize = specialization.size() * sizeof(std::uint32_t);
    spec.pData = specialization.data();

    VkPipelineShaderStageRequiredSubgroupSizeCreateInfo required_size{
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_REQUIRED_SUBGROUP_SIZE_CREATE_INFO};
    required_size.requiredSubgroupSize = context.limits().subgroup_size;
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = specialization.empty() ? nullptr : &spec;
    if (context.limits().pin_subgroup_size) {
      info.stage.pNext = &required_size;
      info.stage.flags = VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
    }
    info.layout = layout_;
    check_vk(vk.vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
             ("vkCreateComputePipelines(" + shader_name + ")").c_str());
  } catch (...) {
    if (module) vk.vkDestroyShaderModule(device, module, nullptr);
    release();
    throw;
  }
  vk.vkDestroyShaderModule(device, module, nullptr);
}

ComputePipeline::~ComputePipeline() { release(); }

VkFormat ComputePipeline::texel_format(std::uint32_t binding) const {
  auto it = texels_.find(binding);
  return it == texels_.end() ? VK_FORMAT_UNDEFINED : it->second;
}

void ComputePipeline::release() {
  const auto& vk = context_.vk();
  if (pipeline_) vk.vkDestroyPipeline(context_.device(), pipeline_, nullptr);
  if (layout_) vk.vkDestroyPipelineLayout(context_.device(), layout_, nullptr);
  if (set_layout_) vk.vkDestroyDescriptorSetLayout(context_.device(), set_layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
}

}  // namespace copvk
