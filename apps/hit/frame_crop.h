#pragma once
// A bundle frame as the mask loss and the IoU see it (SPEC.md "Region of interest and masks"):
// its object and occluder masks cropped to the R x R square about the object, and the crop's
// intrinsics.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"
#include "hit/bundle.h"

namespace copvk::hit {

struct FrameCrop {
  std::vector<std::uint8_t> labels;  // R x R values of copvk::Label
  Intrinsics intrinsics;             // of the crop, in the renderer's convention
  // The object mask's centroid in the full image, continuous pixel coordinates (OpenCV: pixel
  // centres at integers).
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::size_t pixels = 0;  // of the object mask, in the full image
};

// Reads frame i's masks; nullopt where the object mask is empty.
std::optional<FrameCrop> frame_crop(const Bundle& bundle, std::size_t i, int size);

}  // namespace copvk::hit
