#include "tile_layout.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "copvk/engine/error.h"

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
  const std::uint32_t tiles_x = (width + tile.w - 1) / tile.w;
  const std::uint32_t tiles_y = (height + tile.h - 1) / tile.h;
  const std::uint32_t step = tile.h / tile.px;  // rows between a lane's pixels
  std::memset(words, 0, std::size_t(images) * tiles_x * tiles_y * tile.lanes * 4);
  std::memset(tile_objects, 0, std::size_t(images) * tiles_x * tiles_y * 4);
  std::uint32_t largest = 0;
  for (std::uint32_t b = 0; b < images; ++b)
    for (std::uint32_t y = 0; y < height; ++y) {
      const std::uint32_t ly = y % tile.h;
      const std::size_t tile_row = std::size_t(b * tiles_y + y / tile.h) * tiles_x;
      std::uint32_t* row = words + tile_row * tile.lanes + (ly % step) * tile.w;
      const std::uint32_t shift = 2 * (ly / step);
      const std::uint8_t* in = labels + (std::size_t(b) * height + y) * width;
      for (std::uint32_t tx = 0; tx < tiles_x; ++tx) {
        const std::uint32_t x0 = tx * tile.w, n = std::min(tile.w, width - x0);
        std::uint32_t objects = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
          row[tx * tile.lanes + i] |= std::uint32_t(in[x0 + i]) << shift;
          objects += in[x0 + i] == 1;
          largest = std::max<std::uint32_t>(largest, in[x0 + i]);
        }
        tile_objects[tile_row + tx] += objects;
      }
    }
  return largest <= 2;
}

}  // namespace copvk
