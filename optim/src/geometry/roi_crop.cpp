#include "copvk/optim/geometry/roi_crop.h"

#include <algorithm>
#include <cmath>

#include "copvk/engine/error.h"

namespace copvk {

std::optional<CropSquare> object_crop(std::span<const std::uint8_t> object, int width, int height,
                                      double enlarge) {
  if (object.size() != std::size_t(width) * height)
    fail_input("object crop: the mask holds " + std::to_string(object.size()) +
               " pixels, not width x height = " + std::to_string(std::size_t(width) * height));
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (object[std::size_t(y) * width + x]) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  if (x1 < 0) return std::nullopt;
  // The box covers pixels x0..x1, y0..y1: [x0, x1 + 1) x [y0, y1 + 1).
  const double side = enlarge * std::max(x1 + 1 - x0, y1 + 1 - y0);
  const double cx = (x0 + x1 + 1) / 2.0, cy = (y0 + y1 + 1) / 2.0;
  return CropSquare{cx - side / 2, cy - side / 2, side};
}

Intrinsics crop_intrinsics(const PinholeCamera& camera, const CropSquare& crop, int size) {
  // Continuous image x = fx X/Z + cx + 0.5 (OpenCV centres at integers); crop x = (image x -
  // left) size / side.
  const double s = size / crop.side;
  return {float(camera.fx * s), float(camera.fy * s), float((camera.cx + 0.5 - crop.left) * s),
          float((camera.cy + 0.5 - crop.top) * s)};
}

SourcePixel crop_source(const CropSquare& crop, int size, int u, int v) {
  const double s = crop.side / size;
  return {static_cast<long long>(std::floor(crop.left + (u + 0.5) * s)),
          static_cast<long long>(std::floor(crop.top + (v + 0.5) * s))};
}

std::vector<std::uint8_t> crop_labels(std::span<const std::uint8_t> object,
                                      std::span<const std::uint8_t> occluder, int width, int height,
                                      const CropSquare& crop, int size) {
  const std::size_t pixels = std::size_t(width) * height;
  if (object.size() != pixels || (!occluder.empty() && occluder.size() != pixels))
    fail_input("crop labels: masks must hold width x height = " + std::to_string(pixels) +
               " pixels");
  std::vector<std::uint8_t> labels(std::size_t(size) * size);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const SourcePixel p = crop_source(crop, size, u, v);
      Label l = Label::Ignored;
      if (p.x >= 0 && p.y >= 0 && p.x < width && p.y < height) {
        const std::size_t i = std::size_t(p.y) * width + std::size_t(p.x);
        l = object[i]                          ? Label::Object
            : !occluder.empty() && occluder[i] ? Label::Ignored
                                               : Label::Background;
      }
      labels[std::size_t(v) * size + u] = static_cast<std::uint8_t>(l);
    }
  return labels;
}

}  // namespace copvk
