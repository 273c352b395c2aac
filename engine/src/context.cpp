#include "copvk/engine/context.h"

#include <cstdlib>
#include <cstring>
#include <iostream>

#include "copvk/engine/error.h"

namespace copvk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kRequiredSubgroupOps = VK_SUBGROUP_FEATURE_BASIC_BIT |
                                               VK_SUBGROUP_FEATURE_VOTE_BIT |
                                               VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;

std::string type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

struct PhysicalDeviceFacts {
  DeviceInfo info;
  DeviceLimits limits;
  std::uint32_t compute_family = 0;
  bool variable_subgroup_size = false;
};

PhysicalDeviceFacts inspect(const InstanceFunctions& vk, VkPhysicalDevice pd, std::uint32_t index) {
  PhysicalDeviceFacts facts;
  VkPhysicalDeviceSubgroupSizeControlProperties size_control{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES,
                                          &size_control};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES,
                                              &driver};
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
  VkPhysicalDeviceProperties basic{};
  vk.vkGetPhysicalDeviceProperties(pd, &basic);
  const bool vulkan12 = basic.apiVersion >= VK_API_VERSION_1_2;
  if (!vulkan12) {
    // Driver and size-control structures are Vulkan 1.2/1.3; leave them out of the chain.
    subgroup.pNext = nullptr;
  } else if (basic.apiVersion < VK_API_VERSION_1_3) {
    driver.pNext = nullptr;
  }
  if (basic.apiVersion >= VK_API_VERSION_1_1)
    vk.vkGetPhysicalDeviceProperties2(pd, &props);
  else
    props.properties = basic;  // unusable (Vulkan 1.1 needed); still listed by its name

  DeviceInfo& info = facts.info;
  info.index = index;
  info.name = props.properties.deviceName;
  info.type = type_name(props.properties.deviceType);
  info.api_version = props.properties.apiVersion;
  info.driver = vulkan12 ? std::string(driver.driverName) + " " + driver.driverInfo : "unknown";
  info.subgroup_size = subgroup.subgroupSize;

  DeviceLimits& limits = facts.limits;
  limits.max_storage_buffer_range = props.properties.limits.maxStorageBufferRange;
  limits.max_texel_buffer_elements = props.properties.limits.maxTexelBufferElements;
  limits.max_uniform_buffer_range = props.properties.limits.maxUniformBufferRange;
  for (int i = 0; i < 3; ++i)
    limits.max_workgroup_count[i] = props.properties.limits.maxComputeWorkGroupCount[i];
  limits.subgroup_size = subgroup.subgroupSize;
  facts.variable_subgroup_size = basic.apiVersion >= VK_API_VERSION_1_3 &&
                                 size_control.minSubgroupSize != size_control.maxSubgroupSize;

  std::uint32_t family_count = 0;
  vk.vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vk.vkGetPhysicalDeviceQueueFamilyProperties(pd, &family_count, families.data());
  bool have_compute = false;
  for (std::uint32_t i = 0; i < family_count; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    facts.compute_family = i;
    have_compute = true;
    if (families[i].timestampValidBits > 0)
      limits.timestamp_period_ns = props.properties.limits.timestampPeriod;
    break;
  }

  const std::uint32_t sizes_ok = subgroup.subgroupSize;
  if (props.properties.apiVersion < VK_API_VERSION_1_1) {
    info.unusable_reason = "Vulkan 1.1 or newer is required";
  } else if (!have_compute) {
    info.unusable_reason = "no compute queue";
  } else if (!(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) ||
             (subgroup.supportedOperations & kRequiredSubgroupOps) != kRequiredSubgroupOps) {
    info.unusable_reason = "compute shaders lack subgroup basic/vote/arithmetic operations";
  } else if (sizes_ok != 8 && sizes_ok != 16 && sizes_ok != 32 && sizes_ok != 64 &&
             sizes_ok != 128) {
    info.unusable_reason = "unsupported subgroup size " + std::to_string(sizes_ok);
  } else {
    info.usable = true;
  }
  return facts;
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

std::vector<VkPhysicalDevice> physical_devices(const InstanceFunctions& vk, VkInstance instance) {
  std::uint32_t count = 0;
  check_vk(vk.vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check_vk(vk.vkEnumeratePhysicalDevices(instance, &count, devices.data()),
           "vkEnumeratePhysicalDevices");
  devices.resize(count);
  return devices;
}

VkInstance make_instance(const GlobalFunctions& g, bool validation,
                         const VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "copvk";
  app.pEngineName = "copvk";
  app.apiVersion = VK_API_VERSION_1_3;  // subgroup size control is core 1.3; devices cap it
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    std::uint32_t count = 0;
    g.vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> available(count);
    g.vkEnumerateInstanceLayerProperties(&count, available.data());
    bool found = false;
    for (const auto& layer : available)
      found |= std::strcmp(layer.layerName, kValidationLayer) == 0;
    if (!found)
      fail_device(std::string("validation was requested but ") + kValidationLayer +
                  " is not installed (Debian: apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = validation ? messenger_info : nullptr;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  check_vk(g.vkCreateInstance(&info, nullptr, &instance), "vkCreateInstance");
  return instance;
}

}  // namespace

std::vector<DeviceInfo> enumerate_devices() {
  GlobalFunctions g = load_global_functions(system_loader());
  VkInstance instance = make_instance(g, false, nullptr);
  InstanceFunctions vk;
  std::vector<DeviceInfo> result;
  try {
    vk = load_instance_functions(g.vkGetInstanceProcAddr, instance);
    auto devices = physical_devices(vk, instance);
    for (std::uint32_t i = 0; i < devices.size(); ++i)
      result.push_back(inspect(vk, devices[i], i).info);
  } catch (...) {
    if (vk.vkDestroyInstance) vk.vkDestroyInstance(instance, nullptr);
    throw;
  }
  vk.vkDestroyInstance(instance, nullptr);
  return result;
}

Context::Context(const ContextOptions& options) {
  const bool validation = options.validation || env_flag("COPVK_VALIDATION");
  std::string request = options.device;
  if (request.empty()) {
    if (const char* env = std::getenv("COPVK_DEVICE")) request = env;
  }
  global_fns_ = load_global_functions(system_loader());
  try {
    create_instance(validation);
    auto devices = physical_devices(instance_fns_, instance_);
    std::vector<DeviceInfo> infos;
    for (std::uint32_t i = 0; i < devices.size(); ++i)
      infos.push_back(inspect(instance_fns_, devices[i], i).info);
    create_device(static_cast<std::uint32_t>(choose_device(infos, request)));
    create_own_objects();
  } catch (...) {
    release();
    throw;
  }
}

Context::Context(const BorrowedVulkan& borrowed) : owns_device_(false) {
  if (!borrowed.instance || !borrowed.physical_device || !borrowed.device || !borrowed.queue)
    fail_input("BorrowedVulkan needs instance, physical_device, device and queue");
  auto get = borrowed.get_instance_proc_addr ? borrowed.get_instance_proc_addr : system_loader();
  global_fns_ = load_global_functions(get);
  instance_ = borrowed.instance;
  instance_fns_ = load_instance_functions(get, instance_);
  physical_ = borrowed.physical_device;
  device_ = borrowed.device;
  queue_ = borrowed.queue;
  queue_family_ = borrowed.queue_family;
  adopt_device();
  try {
    create_own_objects();
  } catch (...) {
    release();
    throw;
  }
}

void Context::create_instance(bool validation) {
  VkDebugUtilsMessengerCreateInfoEXT messenger{
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &Context::on_validation_message;
  messenger.pUserData = this;
  instance_ = make_instance(global_fns_, validation, &messenger);
  instance_fns_ = load_instance_functions(global_fns_.vkGetInstanceProcAddr, instance_);
  if (validation) {
    if (!instance_fns_.vkCreateDebugUtilsMessengerEXT)
      fail_device("validation layer loaded but vkCreateDebugUtilsMessengerEXT is missing");
    check_vk(
        instance_fns_.vkCreateDebugUtilsMessengerEXT(instance_, &messenger, nullptr, &messenger_),
        "vkCreateDebugUtilsMessengerEXT");
  }
}

void Context::create_device(std::uint32_t physical_index) {
  physical_ = physical_devices(instance_fns_, instance_)[physical_index];
  PhysicalDeviceFacts facts = inspect(instance_fns_, physical_, physical_index);
  queue_family_ = facts.compute_family;

  VkPhysicalDeviceSubgroupSizeControlFeatures size_control{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES};
  VkPhysicalDeviceFeatures2 available{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  if (facts.variable_subgroup_size) {
    available.pNext = &size_control;
    instance_fns_.vkGetPhysicalDeviceFeatures2(physical_, &available);
  }
  VkPhysicalDeviceSubgroupSizeControlFeatures enable_size{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES};
  enable_size.subgroupSizeControl = size_control.subgroupSizeControl;
  enable_size.computeFullSubgroups = size_control.computeFullSubgroups;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = queue_family_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = facts.variable_subgroup_size ? &enable_size : nullptr;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  check_vk(instance_fns_.vkCreateDevice(physical_, &info, nullptr, &device_), "vkCreateDevice");
  device_fns_ = load_device_functions(instance_fns_.vkGetDeviceProcAddr, device_);
  device_fns_.vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
  info_ = facts.info;
  limits_ = facts.limits;
  limits_.pin_subgroup_size = facts.variable_subgroup_size && enable_size.subgroupSizeControl &&
                              enable_size.computeFullSubgroups;
  instance_fns_.vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
}

void Context::adopt_device() {
  auto devices = physical_devices(instance_fns_, instance_);
  std::uint32_t index = 0;
  while (index < devices.size() && devices[index] != physical_) ++index;
  if (index == devices.size())
    fail_input("BorrowedVulkan.physical_device is not a device of BorrowedVulkan.instance");
  PhysicalDeviceFacts facts = inspect(instance_fns_, physical_, index);
  if (!facts.info.usable)
    fail_device("borrowed device cannot run copvk: " + facts.info.unusable_reason);
  info_ = facts.info;
  limits_ = facts.limits;
  device_fns_ = load_device_functions(instance_fns_.vkGetDeviceProcAddr, device_);
  instance_fns_.vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
}

void Context::create_own_objects() {
  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = queue_family_;
  check_vk(device_fns_.vkCreateCommandPool(device_, &pool, nullptr, &command_pool_),
           "vkCreateCommandPool");
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  check_vk(device_fns_.vkCreateFence(device_, &fence, nullptr, &fence_), "vkCreateFence");
}

Context::~Context() { release(); }

void Context::release() {
  if (device_ && device_fns_.vkDestroyFence) {
    if (fence_) device_fns_.vkDestroyFence(device_, fence_, nullptr);
    if (command_pool_) device_fns_.vkDestroyCommandPool(device_, command_pool_, nullptr);
  }
  fence_ = VK_NULL_HANDLE;
  command_pool_ = VK_NULL_HANDLE;
  if (!owns_device_) return;  // borrowed handles stay the host's
  if (device_ && device_fns_.vkDestroyDevice) device_fns_.vkDestroyDevice(device_, nullptr);
  device_ = VK_NULL_HANDLE;
  if (messenger_ && instance_fns_.vkDestroyDebugUtilsMessengerEXT)
    instance_fns_.vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
  messenger_ = VK_NULL_HANDLE;
  if (instance_ && instance_fns_.vkDestroyInstance)
    instance_fns_.vkDestroyInstance(instance_, nullptr);
  instance_ = VK_NULL_HANDLE;
}

std::uint32_t Context::memory_type(std::uint32_t allowed_bits, VkMemoryPropertyFlags required,
                                   VkMemoryPropertyFlags preferred) const {
  std::uint32_t fallback = UINT32_MAX;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if (!(allowed_bits & (1u << i))) continue;
    const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (fallback == UINT32_MAX) fallback = i;
  }
  if (fallback == UINT32_MAX) fail_device("no Vulkan memory type with the required properties");
  return fallback;
}

void Context::submit_and_wait(VkCommandBuffer commands) const {
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &commands;
  check_vk(device_fns_.vkResetFences(device_, 1, &fence_), "vkResetFences");
  check_vk(device_fns_.vkQueueSubmit(queue_, 1, &submit, fence_), "vkQueueSubmit");
  check_vk(device_fns_.vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX),
           "vkWaitForFences");
}

std::vector<std::string> Context::validation_messages() const {
  std::lock_guard lock(messages_mutex_);
  return messages_;
}

void Context::clear_validation_messages() {
  std::lock_guard lock(messages_mutex_);
  messages_.clear();
}

VkBool32 VKAPI_PTR Context::on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                  void* user) {
  auto* self = static_cast<Context*>(user);
  std::string text = std::string(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT
                                     ? "validation error: "
                                     : "validation warning: ") +
                     (data && data->pMessage ? data->pMessage : "");
  std::cerr << "copvk: " << text << "\n";
  std::lock_guard lock(self->messages_mutex_);
  self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

}  // namespace copvk
