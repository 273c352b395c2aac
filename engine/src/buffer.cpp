#include "buffer.h"

#include <algorithm>
#include <utility>

#include "copvk/engine/error.h"

namespace copvk {

Buffer::Buffer(const Context& context, std::size_t bytes, MemoryUse use)
    : context_(&context), bytes_(bytes) {
  const auto& vk = context.vk();
  // Vulkan forbids empty buffers, and a texel view needs whole 16-byte texels; keep size() as
  // asked.
  bytes = std::max<std::size_t>(16, (bytes + 15) / 16 * 16);
  if (bytes > context.limits().max_storage_buffer_range)
    fail_device("a " + std::to_string(bytes >> 20) + " MiB buffer exceeds the device's " +
                std::to_string(context.limits().max_storage_buffer_range >> 20) +
                " MiB storage buffer limit");
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = bytes;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
               VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
               VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check_vk(vk.vkCreateBuffer(context.device(), &info, nullptr, &buffer_), "vkCreateBuffer");

  VkMemoryRequirements needs{};
  vk.vkGetBufferMemoryRequirements(context.device(), buffer_, &needs);
  VkMemoryPropertyFlags required = 0;
  VkMemoryPropertyFlags preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  if (use != MemoryUse::Device) {
    required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    preferred = use == MemoryUse::Readback ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT
                                           : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  }
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = needs.size;
  alloc.memoryTypeIndex = context.memory_type(needs.memoryTypeBits, required, preferred);
  VkResult result = vk.vkAllocateMemory(context.device(), &alloc, nullptr, &memory_);
  if (result != VK_SUCCESS) {
    release();
    check_vk(result, "vkAllocateMemory");
  }
  check_vk(vk.vkBindBufferMemory(context.device(), buffer_, memory_, 0), "vkBindBufferMemory");
  if (use != MemoryUse::Device)
    check_vk(vk.vkMapMemory(context.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_),
             "vkMapMemory");
}

Buffer::~Buffer() { release(); }

VkBufferView Buffer::texel_view(VkFormat format) const {
  for (const auto& [f, view] : texel_views_)
    if (f == format) return view;
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer_;
  info.format = format;
  info.range = VK_WHOLE_SIZE;
  VkBufferView view = VK_NULL_HANDLE;
  check_vk(context_->vk().vkCreateBufferView(context_->device(), &info, nullptr, &view),
           "vkCreateBufferView");
  texel_views_.emplace_back(format, view);
  return view;
}

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    bytes_ = std::exchange(other.bytes_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    texel_views_ = std::exchange(other.texel_views_, {});
  }
  return *this;
}

void Buffer::release() {
  if (!context_) return;
  const auto& vk = context_->vk();
  for (const auto& [format, view] : texel_views_)
    vk.vkDestroyBufferView(context_->device(), view, nullptr);
  texel_views_.clear();
  if (buffer_) vk.vkDestroyBuffer(context_->device(), buffer_, nullptr);
  if (memory_) vk.vkFreeMemory(context_->device(), memory_, nullptr);  // unmaps too
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  context_ = nullptr;
}

}  // namespace copvk
