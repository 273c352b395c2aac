#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "copvk/engine/device_selection.h"
#include "copvk/engine/vulkan_functions.h"

namespace copvk {

struct ContextOptions {
  // Empty: the COPVK_DEVICE environment variable, else the best device. See choose_device().
  std::string device;
  // Enables VK_LAYER_KHRONOS_validation and records every message it sends. Also switched on by
  // COPVK_VALIDATION=1.
  bool validation = false;
};

// Vulkan objects a host application already has. copvk records into its own command pool on
// `queue_family`, submits to `queue` (the host must not use that queue from another thread
// meanwhile), waits only on its own fences and never destroys any of these handles.
struct BorrowedVulkan {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  // The host's loader entry point; null means the system libvulkan.so.1.
  PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
};

struct DeviceLimits {
  std::uint64_t max_storage_buffer_range = 0;
  std::uint64_t max_texel_buffer_elements = 0;
  std::uint32_t max_uniform_buffer_range = 0;
  std::uint32_t max_workgroup_count[3] = {0, 0, 0};
  std::uint32_t subgroup_size = 0;
  float timestamp_period_ns = 0;  // 0 when the queue has no timestamps
  // The device varies its subgroup size and copvk enabled size control: pipelines then ask for
  // full subgroups of `subgroup_size`.
  bool pin_subgroup_size = false;
};

// Lists the physical devices of a temporary instance, with what copvk needs checked.
std::vector<DeviceInfo> enumerate_devices();

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  explicit Context(const BorrowedVulkan& borrowed);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const DeviceFunctions& vk() const { return device_fns_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return command_pool_; }
  const DeviceInfo& device_info() const { return info_; }
  const DeviceLimits& limits() const { return limits_; }
  bool owns_device() const { return owns_device_; }

  // A memory type index with all `required` flags, preferring one that also has `preferred`.
  std::uint32_t memory_type(std::uint32_t allowed_bits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred) const;

  // Submits one command buffer and waits for this submission's fence only.
  void submit_and_wait(VkCommandBuffer commands) const;

  // Messages the validation layer sent so far (owned contexts with validation on).
  std::vector<std::string> validation_messages() const;
  void clear_validation_messages();

 private:
  void create_instance(bool validation);
  void create_device(std::uint32_t physical_index);
  void adopt_device();
  void create_own_objects();
  void release();
  static VkBool32 VKAPI_PTR on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                  const VkDebugUtilsMessengerCallbackDataEXT*,
                                                  void*);

  bool owns_device_ = true;
  GlobalFunctions global_fns_;
  InstanceFunctions instance_fns_;
  DeviceFunctions device_fns_;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;  // always copvk's own
  VkFence fence_ = VK_NULL_HANDLE;               // always copvk's own
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  DeviceLimits limits_;
  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
};

}  // namespace copvk
