#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace copvk::shaders {
// SPIR-V words of an embedded compute shader, by file stem (e.g. "raster_forward").
std::span<const std::uint32_t> spirv(std::string_view name);
// Every embedded module's name.
std::vector<std::string> names();
}  // namespace copvk::shaders
