#pragma once
#include <cstdint>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"

namespace copvk::cli {
// B views of a mesh as COP's crops see it: the object centred, its bounding-sphere diameter
// spanning R / 1.8 pixels (the square crop of docs/method.md, "Crops and masks"), under
// random rotations; fixed seed.
std::vector<View> crop_views(const std::vector<float>& vertices, std::uint32_t size,
                             std::size_t count, std::uint32_t seed);
}  // namespace copvk::cli
