#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "tile_layout.h"

// The shaders read lane l's pixel k of tile (tx, ty) at
// (tx * w + l % w, ty * h + l / w + k * (h / px)) from bits 2k of word tile * lanes + l
// (tile_pixel.glsl, labels.glsl). The host's packing must put every label exactly there.
TEST_CASE("labels are packed where the shaders read them, for every subgroup size", "[layout]") {
  std::mt19937 rng(4);
  for (std::uint32_t lanes : {8u, 16u, 32u, 64u, 128u}) {
    const copvk::TileLayout t = copvk::tile_layout(lanes);
    REQUIRE(t.lanes == lanes);
    REQUIRE(t.w * t.h == lanes * t.px);
    const std::uint32_t W = 37, H = 29, images = 2;
    std::vector<std::uint8_t> labels(images * W * H);
    for (auto& l : labels) l = std::uint8_t(rng() % 3);
    const std::uint32_t tiles_x = (W + t.w - 1) / t.w, tiles_y = (H + t.h - 1) / t.h;
    std::vector<std::uint32_t> words(images * tiles_x * tiles_y * lanes, 0xffffffffu);
    std::vector<std::uint32_t> objects(images * tiles_x * tiles_y, 0xffffffffu);
    copvk::pack_labels(t, W, H, labels.data(), images, words.data(), objects.data());
    std::vector<std::uint32_t> expected_objects(objects.size(), 0);
    std::size_t checked = 0;
    for (std::uint32_t b = 0; b < images; ++b)
      for (std::uint32_t ty = 0; ty < tiles_y; ++ty)
        for (std::uint32_t tx = 0; tx < tiles_x; ++tx)
          for (std::uint32_t l = 0; l < lanes; ++l)
            for (std::uint32_t k = 0; k < t.px; ++k) {
              const std::uint32_t x = tx * t.w + l % t.w;
              const std::uint32_t y = ty * t.h + l / t.w + k * (t.h / t.px);
              if (x >= W || y >= H) continue;
              const std::uint32_t word = words[((b * tiles_y + ty) * tiles_x + tx) * lanes + l];
              REQUIRE(((word >> (2 * k)) & 3u) == labels[(b * H + y) * W + x]);
              expected_objects[(b * tiles_y + ty) * tiles_x + tx] +=
                  labels[(b * H + y) * W + x] == 1;
              ++checked;
            }
    CHECK(checked == labels.size());  // every pixel is some lane's pixel exactly once
    CHECK(objects == expected_objects);
  }
}
