#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "copvk/engine/context.h"

namespace copvk {

enum class MemoryUse {
  Device,    // written and read by shaders only
  Upload,    // written by the host, read by shaders
  Readback,  // written by shaders, read by the host
};

// A storage buffer with its own memory, always owned by copvk, which can also be read as a
// uniform texel buffer. Upload and Readback buffers stay mapped for their whole life.
class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& context, std::size_t bytes, MemoryUse use);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  std::size_t size() const { return bytes_; }
  void* mapped() const { return mapped_; }
  // The buffer as a uniform texel buffer of `format`, made on first use and kept.
  VkBufferView texel_view(VkFormat format) const;
  template <class T>
  T* as() const {
    return static_cast<T*>(mapped_);
  }

 private:
  void release();

  const Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  std::size_t bytes_ = 0;
  void* mapped_ = nullptr;
  mutable std::vector<std::pair<VkFormat, VkBufferView>> texel_views_;
};

}  // namespace copvk
