#pragma once
// A generated frame's pictures, from its noise-free scene: visible object and hand pixels
// (depth-tested on the GPU, engine/depth_rasterizer.h) and a simply shaded RGB image of the
// object and hands over a checkered table at world z = 0 (or a plain background).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "copvk/engine/depth_rasterizer.h"
#include "copvk/optim/hands/hand_mesh.h"
#include "io/triangle_mesh.h"
#include "synth/poses.h"

namespace copvk::synth {

// A pinhole camera, OpenCV convention (the bundle's).
struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
// "epic" (854 x 480, like EPIC-KITCHENS) or "hot3d" (1408 x 1408, like HOT3D's Aria frames).
CameraModel camera_model(const std::string& kind);
// The same camera seeing the same picture at `scale` times the resolution (0 < scale <= 1).
CameraModel scaled(const CameraModel& camera, double scale);

struct FrameImages {
  std::vector<std::uint8_t> object_mask;               // H x W, 0/1: visible object pixels
  std::array<std::vector<std::uint8_t>, 2> hand_mask;  // [left, right]
  std::vector<float> rgb;                              // H x W x 3 in [0, 1]
};

class FrameRenderer {
 public:
  FrameRenderer(const Context& context, const CameraModel& camera, const io::TriangleMesh& object,
                bool table = true);

  // `hands`: [left, right] meshes in their hand frames.
  FrameImages render(const Pose& T_world_from_camera, const Pose& T_world_from_object,
                     const std::array<HandMesh, 2>& hands,
                     const std::array<Pose, 2>& T_world_from_hand);

 private:
  CameraModel camera_;
  io::TriangleMesh object_;
  bool table_;
  DepthRasterizer raster_;
};

}  // namespace copvk::synth
