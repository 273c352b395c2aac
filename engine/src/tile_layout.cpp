#include "tile_layout.h"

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

void pack_labels(const TileLayout& tile, std::uint32_t width, std::uint32_t height,
                 const std::uint8_t* labels, std::uint32_t images, std::uint32_t* words) {
  const std::uint32_t tiles_x = (width + tile.w - 1) / tile.w;
  const std::uint32_t tiles_y = (height + tile.h - 1) / tile.h;
  const std::uint32_t step = tile.h / tile.px;  // rows between a lane's pixels
  std::memset(words, 0, std::size_t(images) * tiles_x * tiles_y * tile.lanes * 4);
  std::vector<std::uint32_t> column_word(width);  // word offset of x within its tile row
  for (std::uint32_t x = 0; x < width; ++x) column_word[x] = (x / tile.w) * tile.lanes + x % tile.w;
  for (std::uint32_t b = 0; b < images; ++b)
    for (std::uint32_t y = 0; y < height; ++y) {
      const std::uint32_t ly = y % tile.h;
      std::uint32_t* row = words + std::size_t((b * tiles_y + y / tile.h) * tiles_x) * tile.lanes +
                           (ly % step) * tile.w;
      const std::uint32_t shift = 2 * (ly / step);
      const std::uint8_t* in = labels + (std::size_t(b) * height + y) * width;
      for (std::uint32_t x = 0; x < width; ++x)
        row[column_word[x]] |= std::uint32_t(in[x]) << shift;
    }
}

}  // namespace copvk
