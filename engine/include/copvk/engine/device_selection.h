#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace copvk {

// What `copvk devices` shows and what a device request is matched against.
struct DeviceInfo {
  std::uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  std::string name;
  std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
  std::string driver;
  std::uint32_t api_version = 0;
  std::uint32_t subgroup_size = 0;
  bool usable = false;  // has a compute queue, Vulkan 1.1 and the subgroup operations copvk needs
  std::string unusable_reason;
};

std::string format_api_version(std::uint32_t version);

// Picks a device: `request` empty means the best usable one (discrete GPU, then integrated,
// then virtual, then CPU); a number is an index; anything else is a case-insensitive substring
// of the device name. Throws copvk::Error (InvalidInput) naming the devices when nothing matches.
std::size_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& request);

}  // namespace copvk
