#pragma once
// overlays/FRAME.png: the frame's image (or, without one, its object mask in grey) with the
// object's silhouette tinted yellow and the hand's blue, as in the paper's figures.
#include <filesystem>
#include <optional>
#include <vector>

#include "io/image_io.h"

namespace copvk::results {

// `base`: the frame's image (any channel count) or nullopt; then `mask` (width x height,
// non-zero = object) is drawn in grey. `object`, `hand`: width x height silhouettes in [0, 1]
// (empty: none); a pixel is covered above 0.5. Returns width x height x 3 RGB values.
std::vector<float> overlay_rgb(const std::optional<io::Image>& base,
                               const std::vector<std::uint8_t>& mask, int width, int height,
                               const std::vector<float>& object, const std::vector<float>& hand);

void write_overlay(const std::filesystem::path& file, int width, int height,
                   const std::vector<float>& rgb);

}  // namespace copvk::results
