#pragma once
// A stable grasp's start followed from a static segment through the unstable segment between
// them by the object's masks alone. With the paper's weights (docs/method.md, "Energies")
// E_pull draws every fingertip onto the object in an unstable segment, so its solution, and the
// start propagated from it into the grasp, can be centimetres off where the masks still show
// where the object went: on a generated mug the pick-up's solution ended 3.7 cm off and no
// start of the grasp came within 3.5 cm of the truth.
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>

#include "copvk/cop/mask_fit.h"
#include "copvk/cop/segment_input.h"
#include "copvk/cop/timeline.h"
#include "copvk/optim/solver/segment_solver.h"

namespace copvk::cop {

// The static segment `from` (solved: T_world_from_object, scale) and the stable grasp `to`,
// one unstable segment between them. Every frame from the static segment's edge to the grasp's
// is fitted to its mask in turn (mask_fit.h), starting at the static pose; the pose at the
// grasp's edge becomes T_hand_from_object there (or, where the hand is not seen there, at the
// grasp's sampled frame nearest it, through the world). None where the static segment's edge
// frame has no camera pose.
std::optional<SegmentStart> tracked_start(SegmentEnergies& energies, const Timeline& timeline,
                                          std::size_t from,
                                          const Eigen::Isometry3d& T_world_from_object,
                                          double scale, std::size_t to, const SegmentInput& to_in,
                                          int render_size, const MaskFitSettings& settings);

}  // namespace copvk::cop
