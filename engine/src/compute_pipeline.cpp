#include "compute_pipeline.h"

#include "copvk/engine/error.h"
#include "shader_registry.h"

namespace copvk {

ComputePipeline::ComputePipeline(const Context& context, const std::string& shader_name,
                                 std::uint32_t bindings, std::uint32_t push_constant_bytes,
                                 const std::vector<std::uint32_t>& specialization,
                                 const TexelBindings& texels, const UniformBindings& uniforms)
    : context_(context),
      name_(shader_name),
      bindings_(bindings),
      push_bytes_(push_constant_bytes),
      texels_(texels),
      uniforms_(uniforms) {
  const auto& vk = context.vk();
  const VkDevice device = context.device();
  const auto words = shaders::spirv(shader_name);

  std::vector<VkDescriptorSetLayoutBinding> layout_bindings(bindings);
  for (std::uint32_t i = 0; i < bindings; ++i) {
    layout_bindings[i].binding = i;
    layout_bindings[i].descriptorType = texel_format(i) != VK_FORMAT_UNDEFINED
                                            ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                        : is_uniform(i) ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                        : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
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
