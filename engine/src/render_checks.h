#pragma once
// Checks of the renderer's inputs, each failing with copvk::Error (InvalidInput) that says what
// is wrong and where.
#include <cstdint>
#include <span>
#include <string>

#include "copvk/engine/context.h"
#include "copvk/engine/silhouette_renderer.h"

namespace copvk {

void check_mesh(const Context& context, std::span<const float> vertices,
                std::span<const std::uint32_t> faces, const RenderSettings& settings);
void check_views(std::span<const View> views);
std::string mib(std::uint64_t bytes);

}  // namespace copvk
