#pragma once
// Double-precision brute-force reference of shaders/depth_raster.comp's rules: a pixel centre
// inside or on the edge of a triangle is covered, perspective-correct depth, nearest wins, ties
// to the lowest triangle index. The test oracle for the GPU, nothing else.
#include <cstdint>
#include <limits>
#include <vector>

namespace copvk::reference {

struct DepthCamera {
  double fx, fy, cx, cy;
  int width, height;
  double near_z = 0.01;
};

// Depth of triangle f at pixel (x, y), or +infinity where f does not cover it (or is skipped).
double triangle_depth_at(const std::vector<float>& vertices,
                         const std::vector<std::uint32_t>& faces, std::size_t f, int x, int y,
                         const DepthCamera& camera);

struct DepthRaster {
  std::vector<std::uint32_t> face;  // H x W, UINT32_MAX where empty
  std::vector<double> depth;        // +infinity where empty
};

DepthRaster depth_raster(const std::vector<float>& vertices,
                         const std::vector<std::uint32_t>& faces, const DepthCamera& camera);

}  // namespace copvk::reference
