#pragma once
// Hard, depth-tested rasterisation of a triangle soup seen by one camera, on the GPU: per pixel
// the nearest triangle and its depth. The synthetic-data generator renders its object and hand
// masks and its shaded images from this (shaders/depth_raster.comp states the exact rules).
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "copvk/engine/context.h"
#include "copvk/engine/silhouette_renderer.h"

namespace copvk {

struct DepthImage {
  static constexpr std::uint32_t kNoFace = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint32_t> face;  // H x W, row-major: the visible triangle or kNoFace
  std::vector<float> depth;         // H x W: its camera-frame z, or +infinity
};

class DepthRasterizer {
 public:
  DepthRasterizer(const Context& context, std::uint32_t width, std::uint32_t height,
                  float near_z = 0.01f);
  ~DepthRasterizer();
  DepthRasterizer(const DepthRasterizer&) = delete;
  DepthRasterizer& operator=(const DepthRasterizer&) = delete;

  // `vertices`: xyz per vertex in the camera frame (x right, y down, z forward), metres;
  // `faces`: 3 indices per triangle. Triangles with a vertex nearer than near_z are skipped.
  DepthImage render(std::span<const float> vertices, std::span<const std::uint32_t> faces,
                    const Intrinsics& K);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copvk
