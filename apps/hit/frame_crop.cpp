#include "hit/frame_crop.h"

#include "copvk/optim/roi_crop.h"
#include "io/image_io.h"

namespace copvk::hit {

std::optional<FrameCrop> frame_crop(const Bundle& bundle, std::size_t i, int size) {
  const Frame& fr = bundle.frames.at(i);
  const int w = fr.camera.width, h = fr.camera.height;
  const io::ImageSize camera{w, h};
  const std::vector<std::uint8_t> object = io::mask_pixels(io::read_image(fr.object_mask, camera));
  const auto crop = object_crop(object, w, h);
  if (!crop) return std::nullopt;
  std::vector<std::uint8_t> occluder;
  for (const auto& file : fr.occluder_masks) {
    const std::vector<std::uint8_t> m = io::mask_pixels(io::read_image(file, camera));
    if (occluder.empty()) occluder.assign(m.size(), 0);
    for (std::size_t p = 0; p < m.size(); ++p) occluder[p] |= m[p];
  }
  FrameCrop out;
  out.labels = crop_labels(object, occluder, w, h, *crop, size);
  out.intrinsics =
      crop_intrinsics({fr.camera.fx, fr.camera.fy, fr.camera.cx, fr.camera.cy}, *crop, size);
  std::size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (object[std::size_t(y) * w + x]) {
        out.centroid += Eigen::Vector2d(x, y);
        ++n;
      }
  out.centroid /= double(n);
  out.pixels = n;
  return out;
}

}  // namespace copvk::hit
