#pragma once
// What one timeline segment gives the optimiser: its sampled frames (docs/method.md, "Poses,
// optimiser and starts": 30 sampled linearly over the frames with an object mask and, in hand
// segments, the hand), their crops, the cameras into the segment's frame (world for static
// segments, hand for hand segments) and the hand's contact vertices in that frame.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "copvk/cop/timeline.h"
#include "copvk/optim/solver/segment_energies.h"

namespace copvk::cop {

struct SegmentInput {
  std::vector<std::size_t> frames;                   // T bundle frame indices, increasing
  std::vector<Eigen::Isometry3d> camera_from_frame;  // T
  std::vector<Eigen::Vector2d> mask_centroids;       // T, image pixels
  std::vector<std::size_t> mask_pixels;              // T, the object mask's area
  SegmentFrames energies;                            // for SegmentEnergies::set_segment
};

// The hand's contact regions at bundle frames `frames`, in the hand frame (camera_from_hand[t]
// the hand's pose at frames[t]), with their angle-weighted normals.
HandContacts hand_contacts(const HandTrack& hand, const std::vector<std::size_t>& frames,
                           const std::vector<Eigen::Isometry3d>& camera_from_hand);

// The segment's frames with an object mask and, for hand segments, a detection of the hand.
std::vector<std::size_t> valid_frames(const Timeline& timeline, const Segment& segment);

// `count` of `valid` spread linearly from the first to the last (all when there are fewer).
std::vector<std::size_t> sample_frames(const std::vector<std::size_t>& valid, std::size_t count);

// Throws copvk::Error (InvalidInput) when the segment has no valid frame.
SegmentInput segment_input(const Timeline& timeline, const Segment& segment, std::size_t count,
                           int render_size);

// The bundle's T_camera_from_frame at frame i for a segment of this type and hand, where known:
// the inverse camera pose for static segments, T_camera_from_hand for hand segments.
std::optional<Eigen::Isometry3d> camera_from_segment_frame(const Timeline& timeline,
                                                           const Segment& segment, std::size_t i);

// The position in `frames` (bundle frame indices) of the frame nearest frame i, the first of
// two as near.
std::size_t nearest_frame(const std::vector<std::size_t>& frames, std::size_t i);

// A resting object's T_camera_from_object at frame f, in frame h's camera: through the world
// where both frames have camera poses, else (and at h = f) unchanged.
Eigen::Isometry3d at_rest_in_frame(const Timeline& timeline,
                                   const Eigen::Isometry3d& camera_from_object, std::size_t f,
                                   std::size_t h);

}  // namespace copvk::cop
