#pragma once
// Frames of hand segments where the object is seen but the segment's hand is not (the hand
// estimator missed it, or it is out of view). Such a frame has no T_camera_from_hand to carry a
// pose in the hand frame, so the segment solver cannot use it, and a pose interpolated or held
// from the frames that have one misses the object moving in the hand: a pan held for 13 frames
// while its handle hand, out of view, lifted it ended up to 17 cm off. Here each such frame is
// fitted to its object mask alone, starting from the pose of its neighbour, frame by frame
// inwards from both ends of each run of them.
#include <cstddef>
#include <vector>

#include "copvk/cop/frame_poses.h"
#include "copvk/cop/mask_fit.h"
#include "copvk/cop/timeline.h"

namespace copvk::cop {

// Frames that lie only in hand segments whose hand is not seen there, increasing. Frames a
// static segment shares, or a hand segment whose hand is seen there, are not among them.
std::vector<std::size_t> unseen_hand_frames(const Timeline& timeline);

struct TrackedFrame {
  std::size_t segment = 0;  // the earliest segment holding the frame
  MaskFit fit;
};

// Fits every unseen-hand frame with an object mask. A run of such frames is fitted from both
// ends inwards, each frame started where its neighbour's pose leaves the object (mask_fit.h);
// the frames of one round go to the GPU together. `samples` give the poses of the frames
// outside the runs (complete_poses). Frames without a mask carry their neighbour's
// pose on but are not returned.
std::vector<TrackedFrame> track_unseen_hand_frames(SegmentEnergies& energies,
                                                   const Timeline& timeline,
                                                   const std::vector<PoseSample>& samples,
                                                   int render_size,
                                                   const MaskFitSettings& settings);

}  // namespace copvk::cop
