#pragma once
#include <cstdint>
#include <span>
#include <string_view>

namespace copvk::shaders {
// SPIR-V words of an embedded compute shader, by file stem (e.g. "raster_forward").
std::span<const std::uint32_t> spirv(std::string_view name);
}  // namespace copvk::shaders
