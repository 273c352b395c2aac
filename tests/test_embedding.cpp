#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <string>

#include "copvk/engine/context.h"
#include "copvk/engine/silhouette_renderer.h"
#include "copvk/engine/vulkan_functions.h"
#include "support/scenes.h"

using namespace copvk;

// The "host application": it makes its own instance and device with the validation layer, hands
// them to copvk through an instrumented vkGetInstanceProcAddr, and checks copvk never destroys
// them nor waits for the whole device or queue.
namespace {

PFN_vkGetInstanceProcAddr real_get_instance_proc = nullptr;
PFN_vkGetDeviceProcAddr real_get_device_proc = nullptr;
PFN_vkDestroyDevice real_destroy_device = nullptr;
PFN_vkDestroyInstance real_destroy_instance = nullptr;
int forbidden_calls = 0;
int validation_messages = 0;

VKAPI_ATTR void VKAPI_CALL counting_destroy_device(VkDevice, const VkAllocationCallbacks*) {
  ++forbidden_calls;
}
VKAPI_ATTR void VKAPI_CALL counting_destroy_instance(VkInstance, const VkAllocationCallbacks*) {
  ++forbidden_calls;
}
VKAPI_ATTR VkResult VKAPI_CALL counting_device_wait_idle(VkDevice) {
  ++forbidden_calls;
  return VK_SUCCESS;
}
VKAPI_ATTR VkResult VKAPI_CALL counting_queue_wait_idle(VkQueue) {
  ++forbidden_calls;
  return VK_SUCCESS;
}

PFN_vkVoidFunction intercept(const char* name) {
  if (!std::strcmp(name, "vkDestroyDevice")) return PFN_vkVoidFunction(counting_destroy_device);
  if (!std::strcmp(name, "vkDestroyInstance")) return PFN_vkVoidFunction(counting_destroy_instance);
  if (!std::strcmp(name, "vkDeviceWaitIdle")) return PFN_vkVoidFunction(counting_device_wait_idle);
  if (!std::strcmp(name, "vkQueueWaitIdle")) return PFN_vkVoidFunction(counting_queue_wait_idle);
  return nullptr;
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL host_get_device_proc(VkDevice device, const char* name) {
  if (auto f = intercept(name)) return f;
  return real_get_device_proc(device, name);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL host_get_instance_proc(VkInstance instance,
                                                                const char* name) {
  if (auto f = intercept(name)) return f;
  if (!std::strcmp(name, "vkGetDeviceProcAddr")) return PFN_vkVoidFunction(host_get_device_proc);
  return real_get_instance_proc(instance, name);
}

VKAPI_ATTR VkBool32 VKAPI_CALL host_messenger(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void*) {
  ++validation_messages;
  UNSCOPED_INFO("validation: " << (data ? data->pMessage : ""));
  return VK_FALSE;
}

template <class F>
F load(VkInstance instance, const char* name) {
  return reinterpret_cast<F>(real_get_instance_proc(instance, name));
}

}  // namespace

TEST_CASE("copvk runs on a host's own device and leaves it alive", "[embedding]") {
  real_get_instance_proc = system_loader();
  auto create_instance = load<PFN_vkCreateInstance>(VK_NULL_HANDLE, "vkCreateInstance");
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                   VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType =
      VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
  messenger_info.pfnUserCallback = host_messenger;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = &messenger_info;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = 1;
  info.ppEnabledLayerNames = &layer;
  info.enabledExtensionCount = 1;
  info.ppEnabledExtensionNames = &extension;
  VkInstance instance = VK_NULL_HANDLE;
  REQUIRE(create_instance(&info, nullptr, &instance) == VK_SUCCESS);
  real_destroy_instance = load<PFN_vkDestroyInstance>(instance, "vkDestroyInstance");
  auto create_messenger =
      load<PFN_vkCreateDebugUtilsMessengerEXT>(instance, "vkCreateDebugUtilsMessengerEXT");
  auto destroy_messenger =
      load<PFN_vkDestroyDebugUtilsMessengerEXT>(instance, "vkDestroyDebugUtilsMessengerEXT");
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  REQUIRE(create_messenger(instance, &messenger_info, nullptr, &messenger) == VK_SUCCESS);

  auto enumerate = load<PFN_vkEnumeratePhysicalDevices>(instance, "vkEnumeratePhysicalDevices");
  std::uint32_t count = 1;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  REQUIRE(enumerate(instance, &count, &physical) >= 0);
  REQUIRE(physical != VK_NULL_HANDLE);
  auto families = load<PFN_vkGetPhysicalDeviceQueueFamilyProperties>(
      instance, "vkGetPhysicalDeviceQueueFamilyProperties");
  std::uint32_t family_count = 0;
  families(physical, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> props(family_count);
  families(physical, &family_count, props.data());
  std::uint32_t family = 0;
  while (family < family_count && !(props[family].queueFlags & VK_QUEUE_COMPUTE_BIT)) ++family;
  REQUIRE(family < family_count);

  float priority = 1;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  VkDevice device = VK_NULL_HANDLE;
  REQUIRE(load<PFN_vkCreateDevice>(instance, "vkCreateDevice")(physical, &device_info, nullptr,
                                                               &device) == VK_SUCCESS);
  real_get_device_proc = load<PFN_vkGetDeviceProcAddr>(instance, "vkGetDeviceProcAddr");
  real_destroy_device =
      reinterpret_cast<PFN_vkDestroyDevice>(real_get_device_proc(device, "vkDestroyDevice"));
  auto get_queue =
      reinterpret_cast<PFN_vkGetDeviceQueue>(real_get_device_proc(device, "vkGetDeviceQueue"));
  VkQueue queue = VK_NULL_HANDLE;
  get_queue(device, family, 0, &queue);

  test::Mesh mesh = test::icosphere(2);
  std::mt19937 rng(3);
  std::vector<View> views = {test::random_view(rng, 3, 30, 32, 32),
                             test::random_view(rng, 3, 30, 32, 32)};
  RenderSettings s;
  s.width = 32;
  s.height = 32;
  forbidden_calls = 0;
  for (int round = 0; round < 2; ++round) {  // a second context on the same device works too
    BorrowedVulkan borrowed{instance, physical, device, family, queue, host_get_instance_proc};
    Context context(borrowed);
    CHECK_FALSE(context.owns_device());
    SilhouetteRenderer renderer(context, mesh.vertices, mesh.faces, s);
    auto sil = renderer.render(views);
    auto ref = reference::silhouette(test::reference_scene(mesh, views[1], 32, 32));
    double worst = 0;
    for (std::size_t i = 0; i < ref.silhouette.size(); ++i)
      worst = std::max(worst, std::abs(double(sil[32 * 32 + i]) - ref.silhouette[i]));
    CHECK(worst <= 1e-4);
  }
  CHECK(forbidden_calls == 0);

  // The device is still the host's and still works: it can wait on it and then destroy it.
  auto wait_idle =
      reinterpret_cast<PFN_vkDeviceWaitIdle>(real_get_device_proc(device, "vkDeviceWaitIdle"));
  CHECK(wait_idle(device) == VK_SUCCESS);
  real_destroy_device(device, nullptr);
  destroy_messenger(instance, messenger, nullptr);
  real_destroy_instance(instance, nullptr);
  CHECK(validation_messages == 0);
}
