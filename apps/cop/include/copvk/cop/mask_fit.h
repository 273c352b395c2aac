#pragma once
// Object poses fitted to single frames' object masks alone (E_mask, one camera-frame pose per
// frame, the scale held): for frames the segment solver cannot use, and for following the
// object from frame to frame where nothing but its mask says where it went.
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "copvk/cop/timeline.h"
#include "copvk/optim/solver/segment_solver.h"

namespace copvk::cop {

struct MaskFitSettings {
  int iterations = 50;  // per frame
  AdamSettings adam;
  float sigma_start = 1.64f, sigma_end = 0.1f;  // px^2 at the energies' render size
};

struct FramePoseGuess {
  std::size_t frame_index = 0;
  Eigen::Isometry3d T_camera_from_object = Eigen::Isometry3d::Identity();
  double scale = 1;
};

struct MaskFit {
  FramePoseGuess pose;    // the fitted pose, or the start where the fit did not raise the IoU
  bool has_mask = false;  // false: the frame has no object mask, and the pose is the start
  double start_iou = 0, iou = 0;  // occlusion-aware IoU at the start and at `pose`
};

// `from` moved to frame i: the object where `from` leaves it in the world, or in the camera
// frame where either frame lacks a camera pose.
FramePoseGuess carried(const Timeline& timeline, const FramePoseGuess& from, std::size_t i);

// Fits each start at its own frame, all of one scale in one batch (`energies`: the object at
// `render_size`; its segment set is replaced).
std::vector<MaskFit> fit_to_masks(SegmentEnergies& energies, const Timeline& timeline,
                                  std::span<const FramePoseGuess> starts, int render_size,
                                  const MaskFitSettings& settings);

// Follows the object from `from` through `frames` in their order, each frame started where the
// one before it left the object.
std::vector<MaskFit> follow_masks(SegmentEnergies& energies, const Timeline& timeline,
                                  const FramePoseGuess& from, std::span<const std::size_t> frames,
                                  int render_size, const MaskFitSettings& settings);

}  // namespace copvk::cop
