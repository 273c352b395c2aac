#include "results/overlay.h"

#include <algorithm>

#include "copvk/engine/error.h"

namespace copvk::results {
namespace {

constexpr float kYellow[3] = {1.0f, 0.85f, 0.0f}, kBlue[3] = {0.1f, 0.35f, 1.0f};
constexpr float kTint = 0.55f;  // how much of the colour covers the image

}  // namespace

std::vector<float> overlay_rgb(const std::optional<io::Image>& base,
                               const std::vector<std::uint8_t>& mask, int width, int height,
                               const std::vector<float>& object, const std::vector<float>& hand) {
  const std::size_t n = std::size_t(width) * height;
  if (base && (base->width != width || base->height != height))
    fail_input("overlay: the image is " + std::to_string(base->width) + "x" +
               std::to_string(base->height) + ", not the camera's " + std::to_string(width) + "x" +
               std::to_string(height));
  if ((!base && mask.size() != n) || (!object.empty() && object.size() != n) ||
      (!hand.empty() && hand.size() != n))
    fail_input("overlay: masks and silhouettes must hold width x height values");
  std::vector<float> rgb(n * 3);
  for (std::size_t p = 0; p < n; ++p) {
    float c[3];
    if (base) {
      const int ch = base->channels;
      for (int k = 0; k < 3; ++k) c[k] = base->pixels[p * ch + (ch >= 3 ? k : 0)];
    } else {
      std::fill(c, c + 3, mask[p] ? 0.6f : 0.15f);
    }
    const auto tint = [&](const float* colour) {
      for (int k = 0; k < 3; ++k) c[k] = (1 - kTint) * c[k] + kTint * colour[k];
    };
    if (!hand.empty() && hand[p] > 0.5f) tint(kBlue);
    if (!object.empty() && object[p] > 0.5f) tint(kYellow);
    for (int k = 0; k < 3; ++k) rgb[3 * p + k] = std::clamp(c[k], 0.0f, 1.0f);
  }
  return rgb;
}

void write_overlay(const std::filesystem::path& file, int width, int height,
                   const std::vector<float>& rgb) {
  io::write_rgb_png(file, width, height, rgb);
}

}  // namespace copvk::results
