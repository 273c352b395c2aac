#pragma once
// The initialisations of each segment type (SPEC.md "initialisations") and the propagated one
// that carries a solved segment's pose into the next (SPEC.md "Propagation").
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "cop/grasp_priors_file.h"
#include "cop/segment_input.h"
#include "copvk/optim/segment_solver.h"
#include "hit/bundle.h"

namespace copvk::cop {

// Where the rays through the static frames' mask centroids meet (least squares, world frame);
// 0.5 m along the mean ray from the mean camera centre when they are too close to parallel
// (under 2 degrees apart) or meet behind a camera.
Eigen::Vector3d triangulate_mask_rays(const hit::Bundle& bundle, const SegmentInput& input);

// Static: the object upright (its z axis along the world's) at `count` yaws 2 pi i / count,
// its centre at the triangulated point.
std::vector<SegmentStart> static_starts(const hit::Bundle& bundle, const SegmentInput& input,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t count = 10);

// The centre of the hand's palm regions (those after the fingertips) in the hand frame, mean
// over the segment's frames.
Eigen::Vector3d palm_centre(const SegmentInput& input);

// Stable grasps: the priors for (category, hand) where `priors` has them, else rotations
// spread over SO(3) with the object's centre at the palm centre.
std::vector<SegmentStart> stable_starts(const GraspPriors* priors, const std::string& category,
                                        const std::string& hand, const SegmentInput& input,
                                        const Eigen::Vector3d& object_centre, double scale);

// Unstable contact: the identity T_hand_from_object.
std::vector<SegmentStart> unstable_starts(double scale);

// A solved segment's pose at the frame nearest `to`, as T_to_frame_from_object of `to` at its
// valid frame nearest to that one (through the world frame where both frames have camera
// poses, else assuming the two frames' cameras coincide). With `at_rest`, from a static
// segment into an unstable one whose frames all have camera poses, every frame of `to` gets its
// own start: the object where the static segment left it in the world. `poses`: the solved
// segment's T T_frame_from_object at `from_input.frames`.
SegmentStart propagated_start(const hit::Bundle& bundle, std::size_t from,
                              const SegmentInput& from_input,
                              const std::vector<Eigen::Isometry3d>& poses, double scale,
                              std::size_t to, const SegmentInput& to_input, bool at_rest = true);

}  // namespace copvk::cop
