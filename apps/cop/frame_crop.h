#pragma once
// A timeline frame as the mask loss and the IoU see it (docs/method.md, "Crops and masks"): its
// object and occluder masks cropped to the R x R square about the object, and the crop's
// intrinsics.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "copvk/cop/timeline.h"
#include "copvk/engine/silhouette_renderer.h"

namespace copvk::cop {

struct FrameCrop {
  std::vector<std::uint8_t> labels;  // R x R values of copvk::Label
  Intrinsics intrinsics;             // of the crop, in the renderer's convention
  // The object mask's centroid in the full image, continuous pixel coordinates (OpenCV: pixel
  // centres at integers).
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::size_t pixels = 0;  // of the object mask, in the full image
};

// The crop of one frame's masks (camera.width x camera.height each); nullopt where the object
// mask is empty.
std::optional<FrameCrop> crop_frame(const FrameMasks& masks, const Camera& camera, int size);

// Timeline frame i's crop (frame_masks); nullopt where its object mask is empty.
std::optional<FrameCrop> frame_crop(const Timeline& timeline, std::size_t i, int size);

}  // namespace copvk::cop
