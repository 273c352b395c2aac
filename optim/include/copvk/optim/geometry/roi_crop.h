#pragma once
// The per-frame region of interest (docs/method.md, "Crops and masks"): the tight box of the
// object mask made square with side 1.8 max(w, h) about its centre, cropped and resized to
// R x R by nearest-neighbour sampling; crop pixels outside the image are ignored.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"

namespace copvk {

// A camera as datasets give it: OpenCV convention, pixel centres at integer coordinates.
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// The square in continuous image coordinates (pixel (i, j) covers [i, i+1) x [j, j+1)).
struct CropSquare {
  double left = 0, top = 0, side = 0;
};

// `object`: width x height, non-zero = object. None when the mask is empty.
std::optional<CropSquare> object_crop(std::span<const std::uint8_t> object, int width, int height,
                                      double enlarge = 1.8);

// The crop's intrinsics in the renderer's convention (Intrinsics), so that the renderer's
// R x R image of the crop samples what the camera saw at the crop pixels' centres.
Intrinsics crop_intrinsics(const PinholeCamera& camera, const CropSquare& crop, int size);

// The crop pixel (u, v)'s source pixel in the image, by nearest-neighbour sampling of its
// centre; may lie outside the image.
struct SourcePixel {
  long long x, y;
};
SourcePixel crop_source(const CropSquare& crop, int size, int u, int v);

// R x R labels (Label values): object where the object mask is set, else ignored where an
// occluder mask is set (object wins) or the source pixel is outside the image, else background.
// `occluder` may be empty (no occluders).
std::vector<std::uint8_t> crop_labels(std::span<const std::uint8_t> object,
                                      std::span<const std::uint8_t> occluder, int width, int height,
                                      const CropSquare& crop, int size);

}  // namespace copvk
