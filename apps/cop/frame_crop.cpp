#include "cop/frame_crop.h"

#include "copvk/optim/geometry/roi_crop.h"

namespace copvk::cop {

std::optional<FrameCrop> crop_frame(const FrameMasks& masks, const Camera& camera, int size) {
  const int w = camera.width, h = camera.height;
  const auto crop = object_crop(masks.object, w, h);
  if (!crop) return std::nullopt;
  FrameCrop out;
  out.labels = crop_labels(masks.object, masks.occluder, w, h, *crop, size);
  out.intrinsics = crop_intrinsics({camera.fx, camera.fy, camera.cx, camera.cy}, *crop, size);
  std::size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (masks.object[std::size_t(y) * w + x]) {
        out.centroid += Eigen::Vector2d(x, y);
        ++n;
      }
  out.centroid /= double(n);
  out.pixels = n;
  return out;
}

std::optional<FrameCrop> frame_crop(const Timeline& timeline, std::size_t i, int size) {
  return crop_frame(frame_masks(timeline, i), timeline.frames.at(i).camera, size);
}

}  // namespace copvk::cop
