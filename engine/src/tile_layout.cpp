#include "tile_layout.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "copvk/engine/error.h"
#include "dispatch_size.h"

namespace copvk {

TileLayout tile_layout(std::uint32_t subgroup_size) {
  switch (subgroup_size) {
    case 8:
      return {8, 8, 8, 8};
    case 16:
      return {8, 8, 4, 16};
    case 32:
      return {8, 4, 1, 32};
    case 64:
      return {8, 8, 1, 64};
    case 128:
      return {16, 8, 1, 128};
    default:
      fail_device("unsupported subgroup size " + std::to_string(subgroup_size));
  }
}

bool pack_labels(const TileLayout& tile, std::uint32_t width, std::uint32_t height,
                 const std::uint8_t* labels, std::uint32_t images, std::uint32_t* words,
                 std::uint32_t* tile_objects) {
  const std::uint32_t tiles_x = div_up(width, tile.w), tiles_y = div_up(height, tile.h);
  const std::uint32_t step = tile.h / tile.px;  // rows between a lane's pixels
  std::uint32_t largest = 0;
  // Word by word, as the shaders read them: lane l of tile (tx, ty) holds the pixels
  // (tx w + l % w, ty h + l / w + k step), k < px, at bits 2k.
  for (std::uint32_t b = 0; b < images; ++b) {
    const std::uint8_t* image = labels + std::size_t(b) * width * height;
    for (std::uint32_t ty = 0; ty < tiles_y; ++ty)
      for (std::uint32_t tx = 0; tx < tiles_x; ++tx) {
        const std::size_t t = (std::size_t(b) * tiles_y + ty) * tiles_x + tx;
        std::uint32_t objects = 0;
        for (std::uint32_t l = 0; l < tile.lanes; ++l) {
          const std::uint32_t x = tx * tile.w + l % tile.w;
          const std::uint32_t y0 = ty * tile.h + l / tile.w;
          std::uint32_t word = 0;
          if (x < width)
            for (std::uint32_t k = 0, y = y0; k < tile.px && y < height; ++k, y += step) {
              const std::uint32_t label = image[std::size_t(y) * width + x];
              word |= label << (2 * k);
              objects += label == 1;
              largest = std::max(largest, label);
            }
          words[t * tile.lanes + l] = word;
        }
        tile_objects[t] = objects;
      }
  }
  return largest <= 2;
}

}  // namespace copvk
