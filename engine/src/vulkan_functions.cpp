#include "copvk/engine/vulkan_functions.h"

#include <dlfcn.h>

#include <string>

#include "copvk/engine/error.h"

namespace copvk {

PFN_vkGetInstanceProcAddr system_loader() {
  static PFN_vkGetInstanceProcAddr loader = [] {
    void* library = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!library) library = dlopen("libvulkan.so", RTLD_NOW | RTLD_LOCAL);
    if (!library)
      fail_device(
          "no Vulkan loader found (libvulkan.so.1); install libvulkan1 and a driver, e.g. "
          "mesa-vulkan-drivers for the CPU device lavapipe");
    auto get = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(library, "vkGetInstanceProcAddr"));
    if (!get) fail_device("libvulkan.so.1 does not export vkGetInstanceProcAddr");
    return get;
  }();
  return loader;
}

GlobalFunctions load_global_functions(PFN_vkGetInstanceProcAddr get_instance_proc) {
  GlobalFunctions f;
  f.vkGetInstanceProcAddr = get_instance_proc;
#define COPVK_LOAD_GLOBAL(name) \
  f.name = reinterpret_cast<PFN_##name>(get_instance_proc(VK_NULL_HANDLE, #name));
  COPVK_GLOBAL_FUNCTIONS(COPVK_LOAD_GLOBAL)
#undef COPVK_LOAD_GLOBAL
  if (!f.vkCreateInstance) fail_device("the Vulkan loader does not provide vkCreateInstance");
  return f;
}

InstanceFunctions load_instance_functions(PFN_vkGetInstanceProcAddr get_instance_proc,
                                          VkInstance instance) {
  InstanceFunctions f;
#define COPVK_LOAD_INSTANCE(name)                                            \
  f.name = reinterpret_cast<PFN_##name>(get_instance_proc(instance, #name)); \
  if (!f.name) fail_device(std::string("Vulkan instance function missing: ") + #name);
  COPVK_INSTANCE_FUNCTIONS(COPVK_LOAD_INSTANCE)
#undef COPVK_LOAD_INSTANCE
#define COPVK_LOAD_OPTIONAL(name) \
  f.name = reinterpret_cast<PFN_##name>(get_instance_proc(instance, #name));
  COPVK_DEBUG_FUNCTIONS(COPVK_LOAD_OPTIONAL)
#undef COPVK_LOAD_OPTIONAL
  return f;
}

DeviceFunctions load_device_functions(PFN_vkGetDeviceProcAddr get_device_proc, VkDevice device) {
  DeviceFunctions f;
#define COPVK_LOAD_DEVICE(name)                                          \
  f.name = reinterpret_cast<PFN_##name>(get_device_proc(device, #name)); \
  if (!f.name) fail_device(std::string("Vulkan device function missing: ") + #name);
  COPVK_DEVICE_FUNCTIONS(COPVK_LOAD_DEVICE)
#undef COPVK_LOAD_DEVICE
  return f;
}

void check_vk(int result, const char* what) {
  if (result >= 0) return;
  std::string name;
  switch (result) {
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      name = "VK_ERROR_OUT_OF_HOST_MEMORY";
      break;
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      name = "VK_ERROR_OUT_OF_DEVICE_MEMORY";
      break;
    case VK_ERROR_INITIALIZATION_FAILED:
      name = "VK_ERROR_INITIALIZATION_FAILED";
      break;
    case VK_ERROR_DEVICE_LOST:
      name = "VK_ERROR_DEVICE_LOST";
      break;
    case VK_ERROR_LAYER_NOT_PRESENT:
      name = "VK_ERROR_LAYER_NOT_PRESENT";
      break;
    case VK_ERROR_EXTENSION_NOT_PRESENT:
      name = "VK_ERROR_EXTENSION_NOT_PRESENT";
      break;
    case VK_ERROR_FEATURE_NOT_PRESENT:
      name = "VK_ERROR_FEATURE_NOT_PRESENT";
      break;
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      name = "VK_ERROR_INCOMPATIBLE_DRIVER";
      break;
    default:
      name = "VkResult " + std::to_string(result);
  }
  fail_device(std::string(what) + " failed: " + name);
}

}  // namespace copvk
