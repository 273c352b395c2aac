#include "copvk/engine/device_selection.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "copvk/engine/error.h"

namespace copvk {
namespace {

int type_rank(const std::string& type) {
  if (type == "discrete") return 0;
  if (type == "integrated") return 1;
  if (type == "virtual") return 2;
  if (type == "cpu") return 3;
  return 4;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string describe(const std::vector<DeviceInfo>& devices) {
  std::string text;
  for (const auto& d : devices)
    text += "\n  [" + std::to_string(d.index) + "] " + d.name + " (" + d.type + ")" +
            (d.usable ? "" : " unusable: " + d.unusable_reason);
  return text.empty() ? "\n  (none)" : text;
}

}  // namespace

std::string format_api_version(std::uint32_t v) {
  return std::to_string(v >> 22) + "." + std::to_string((v >> 12) & 0x3ff) + "." +
         std::to_string(v & 0xfff);
}

std::size_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& request) {
  if (request.empty()) {
    std::size_t best = devices.size();
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (!devices[i].usable) continue;
      if (best == devices.size() || type_rank(devices[i].type) < type_rank(devices[best].type))
        best = i;
    }
    if (best == devices.size())
      fail_device("no usable Vulkan device; devices found:" + describe(devices));
    return best;
  }
  std::size_t index = 0;
  auto [end, ec] = std::from_chars(request.data(), request.data() + request.size(), index);
  if (ec == std::errc() && end == request.data() + request.size()) {
    if (index >= devices.size())
      fail_input("device index " + request + " is out of range; devices:" + describe(devices));
    if (!devices[index].usable)
      fail_input("device " + request + " cannot run copvk: " + devices[index].unusable_reason);
    return index;
  }
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (devices[i].usable && lower(devices[i].name).find(lower(request)) != std::string::npos)
      return i;
  fail_input("no usable device name contains '" + request + "'; devices:" + describe(devices));
}

}  // namespace copvk
