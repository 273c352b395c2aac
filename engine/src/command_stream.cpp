#include "command_stream.h"

#include <cstring>
#include <map>

#include "copvk/engine/error.h"

namespace copvk {
namespace {
constexpr std::uint32_t kSetsPerPool = 64;
constexpr std::uint32_t kBuffersPerSet = 16;
constexpr std::uint32_t kMaxQueries = 1024;
}  // namespace

CommandStream::CommandStream(const Context& context, bool timestamps)
    : context_(context), timestamps_(timestamps && context.limits().timestamp_period_ns > 0) {
  const auto& vk = context.vk();
  VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  info.commandPool = context.command_pool();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  check_vk(vk.vkAllocateCommandBuffers(context.device(), &info, &commands_),
           "vkAllocateCommandBuffers");
  if (timestamps_) {
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = kMaxQueries;
    check_vk(vk.vkCreateQueryPool(context.device(), &q, nullptr, &queries_), "vkCreateQueryPool");
  }
}

CommandStream::~CommandStream() {
  const auto& vk = context_.vk();
  for (VkDescriptorPool pool : pools_) vk.vkDestroyDescriptorPool(context_.device(), pool, nullptr);
  if (queries_) vk.vkDestroyQueryPool(context_.device(), queries_, nullptr);
  // The command buffer goes back with the context's pool; freeing it needs no wait.
}

void CommandStream::begin() {
  const auto& vk = context_.vk();
  for (std::size_t i = 0; i < pools_used_; ++i)
    check_vk(vk.vkResetDescriptorPool(context_.device(), pools_[i], 0), "vkResetDescriptorPool");
  pools_used_ = pools_.empty() ? 0 : 1;
  check_vk(vk.vkResetCommandBuffer(commands_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check_vk(vk.vkBeginCommandBuffer(commands_, &info), "vkBeginCommandBuffer");
  query_labels_.clear();
  queries_used_ = 0;
  if (timestamps_) {
    vk.vkCmdResetQueryPool(commands_, queries_, 0, kMaxQueries);
    vk.vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, queries_used_++);
  }
}

VkDescriptorSet CommandStream::allocate_set(VkDescriptorSetLayout layout) {
  const auto& vk = context_.vk();
  for (;;) {
    if (pools_used_ == 0 || pools_used_ > pools_.size()) {
      if (pools_used_ == 0) pools_used_ = 1;
      if (pools_used_ > pools_.size()) {
        VkDescriptorPoolSize sizes[3] = {
            {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * kBuffersPerSet},
            {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kSetsPerPool * kBuffersPerSet},
            {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kSetsPerPool * kBuffersPerSet}};
        VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        info.maxSets = kSetsPerPool;
        info.poolSizeCount = 3;
        info.pPoolSizes = sizes;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        check_vk(vk.vkCreateDescriptorPool(context_.device(), &info, nullptr, &pool),
                 "vkCreateDescriptorPool");
        pools_.push_back(pool);
      }
    }
    VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    info.descriptorPool = pools_[pools_used_ - 1];
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkResult result = vk.vkAllocateDescriptorSets(context_.device(), &info, &set);
    if (result == VK_SUCCESS) return set;
    if (result != VK_ERROR_OUT_OF_POOL_MEMORY && result != VK_ERROR_FRAGMENTED_POOL)
      check_vk(result, "vkAllocateDescriptorSets");
    ++pools_used_;
  }
}

void CommandStream::fill(const Buffer& buffer, std::uint32_t value, std::size_t bytes) {
  if (bytes == 0) return;
  context_.vk().vkCmdFillBuffer(commands_, buffer.handle(), 0, bytes, value);
  barrier();
}

void CommandStream::copy(const Buffer& from, const Buffer& to, std::size_t bytes) {
  if (bytes == 0) return;
  VkBufferCopy region{0, 0, bytes};
  context_.vk().vkCmdCopyBuffer(commands_, from.handle(), to.handle(), 1, &region);
  barrier();
}

void CommandStream::dispatch(const ComputePipeline& pipeline,
                             std::initializer_list<const Buffer*> buffers,
                             const void* push_constants, std::uint32_t groups_x,
                             std::uint32_t groups_y, std::uint32_t groups_z) {
  if (groups_x == 0 || groups_y == 0 || groups_z == 0) return;
  const auto& max = context_.limits().max_workgroup_count;
  if (groups_x > max[0] || groups_y > max[1] || groups_z > max[2])
    fail_device("internal: " + pipeline.name() + " dispatch exceeds the device's workgroup count");
  bind(pipeline, buffers, push_constants);
  context_.vk().vkCmdDispatch(commands_, groups_x, groups_y, groups_z);
  after_dispatch(pipeline);
}

void CommandStream::dispatch_indirect(const ComputePipeline& pipeline,
                                      std::initializer_list<const Buffer*> buffers,
                                      const void* push_constants, const Buffer& args) {
  bind(pipeline, buffers, push_constants);
  context_.vk().vkCmdDispatchIndirect(commands_, args.handle(), 0);
  after_dispatch(pipeline);
}

void CommandStream::bind(const ComputePipeline& pipeline,
                         std::initializer_list<const Buffer*> buffers, const void* push_constants) {
  const auto& vk = context_.vk();
  if (buffers.size() != pipeline.bindings() || buffers.size() > kBuffersPerSet)
    fail_device("internal: " + pipeline.name() + " takes " + std::to_string(pipeline.bindings()) +
                " buffers, got " + std::to_string(buffers.size()));
  VkDescriptorSet set = allocate_set(pipeline.set_layout());
  std::vector<VkDescriptorBufferInfo> infos;
  std::vector<VkBufferView> views;
  std::vector<VkWriteDescriptorSet> writes;
  infos.reserve(buffers.size());
  views.reserve(buffers.size());
  std::uint32_t i = 0;
  for (const Buffer* b : buffers) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = i;
    w.descriptorCount = 1;
    w.descriptorType = descriptor_type(pipeline.kind(i));
    if (VkFormat format = pipeline.texel_format(i); format != VK_FORMAT_UNDEFINED) {
      views.push_back(b->texel_view(format));
      w.pTexelBufferView = &views.back();
    } else {
      infos.push_back({b->handle(), 0, VK_WHOLE_SIZE});
      w.pBufferInfo = &infos.back();
    }
    writes.push_back(w);
    ++i;
  }
  vk.vkUpdateDescriptorSets(context_.device(), static_cast<std::uint32_t>(writes.size()),
                            writes.data(), 0, nullptr);
  vk.vkCmdBindPipeline(commands_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline());
  vk.vkCmdBindDescriptorSets(commands_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0, 1,
                             &set, 0, nullptr);
  if (pipeline.push_constant_bytes())
    vk.vkCmdPushConstants(commands_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                          pipeline.push_constant_bytes(), push_constants);
}

void CommandStream::after_dispatch(const ComputePipeline& pipeline) {
  const auto& vk = context_.vk();
  if (timestamps_ && queries_used_ < kMaxQueries) {
    vk.vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries_,
                           queries_used_++);
    query_labels_.push_back(pipeline.name());
  }
  barrier();
}

void CommandStream::barrier() {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                    VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                    VK_ACCESS_HOST_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  context_.vk().vkCmdPipelineBarrier(
      commands_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
          VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
      0, 1, &b, 0, nullptr, 0, nullptr);
}

void CommandStream::submit_and_wait() {
  const auto& vk = context_.vk();
  check_vk(vk.vkEndCommandBuffer(commands_), "vkEndCommandBuffer");
  context_.submit_and_wait(commands_);
  timings_.clear();
  if (!timestamps_ || queries_used_ < 2) return;
  std::vector<std::uint64_t> ticks(queries_used_);
  check_vk(vk.vkGetQueryPoolResults(context_.device(), queries_, 0, queries_used_,
                                    ticks.size() * sizeof(std::uint64_t), ticks.data(),
                                    sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT),
           "vkGetQueryPoolResults");
  std::map<std::string, double> per_label;
  const double ns = context_.limits().timestamp_period_ns;
  for (std::size_t i = 0; i + 1 < ticks.size(); ++i)
    per_label[query_labels_[i]] += double(ticks[i + 1] - ticks[i]) * ns * 1e-6;
  timings_.assign(per_label.begin(), per_label.end());
}

std::vector<std::pair<std::string, double>> CommandStream::timings() const { return timings_; }

}  // namespace copvk
