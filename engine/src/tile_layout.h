#pragma once
// How the raster shaders cut an image into tiles for a subgroup size.
#include <cstdint>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"

namespace copvk {

// A tile is w x h pixels, one subgroup; each invocation renders px of them, one above the
// other, so that a list entry loaded once serves the whole tile. 8x8 tiles measured fastest on
// lavapipe's 8-wide subgroups (8x4: 123, 8x8: 142, 8x16: 136 images/s, mug at R = 256).
struct TileLayout {
  std::uint32_t w, h, px, lanes;
  bool operator==(const TileLayout&) const = default;
};

TileLayout tile_layout(std::uint32_t subgroup_size);

// Labels (width x height bytes per image) in the shaders' tile order (shaders/labels.glsl):
// one word per (tile, lane), 2 bits per pixel of the lane's column. Also counts the object
// pixels of every tile into `tile_objects` (one per tile, image after image). Returns false if
// any label is above 2 (the words are then meaningless).
bool pack_labels(const TileLayout& tile, std::uint32_t width, std::uint32_t height,
                 const std::uint8_t* labels, std::uint32_t images, std::uint32_t* words,
                 std::uint32_t* tile_objects);

struct MaskTargets::Packed {
  std::uint32_t width, height;
  TileLayout tile;
  std::size_t images;
  std::vector<std::uint32_t> words;          // pack_labels' words, all images
  std::vector<std::uint32_t> tile_objects;   // object pixels per tile
  std::vector<std::uint32_t> image_objects;  // object pixels per image
};

}  // namespace copvk
