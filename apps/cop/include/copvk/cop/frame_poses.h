#pragma once
// The object's pose in every frame of a timeline, from the poses optimised at the segments'
// sampled frames and interpolated between them.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "copvk/cop/timeline.h"

namespace copvk::cop {

// The pose the optimiser found in one of its frames.
struct PoseSample {
  std::size_t frame_index = 0;  // into Timeline::frames
  std::size_t segment = 0;      // into Timeline::segments
  Matrix4 T_camera_from_object{};
  double scale = 1;
  bool mask_only = false;  // fitted to the object mask alone: the segment's hand is not seen
};

struct FramePose {
  std::int64_t frame = 0;
  std::size_t segment = 0;
  bool optimised = false;
  bool mask_only = false;  // optimised to the object mask alone (PoseSample::mask_only)
  Matrix4 T_world_from_object{}, T_camera_from_object{};
  std::optional<Matrix4> T_hand_from_object;  // hand segments where the hand is seen
  double scale = 1;
};

// One record per frame of the timeline's segments, in frame order. A frame two segments share
// belongs to the one with a sample there, else to the earlier. Between two samples of a segment
// the pose is interpolated (slerp and lerp; scale linearly) in the hand frame where the hand is
// seen in the frame and both samples, else in the world frame where all three have camera
// poses, else in the camera frame; before the first and after the last sample it is held.
// Where a frame has no T_world_from_camera its camera frame stands for the world frame. Throws
// copvk::Error when a segment has no sample.
std::vector<FramePose> complete_poses(const Timeline& timeline,
                                      const std::vector<PoseSample>& samples);

}  // namespace copvk::cop
