#pragma once
// The bundle's ground-truth object pose in a frame's camera, and the ADD of a pose track
// against it: shared by `copvk eval` and the per-initialisation diagnostic of a run's
// segments.json.
#include <Eigen/Geometry>
#include <optional>
#include <span>

#include "eval/eval_object.h"
#include "hit/bundle.h"

namespace copvk::eval {

// The ground-truth T_camera_from_object of frame i, where known. The exact camera where the
// bundle has it, else the frame's; without either the camera frame is the world frame.
std::optional<Eigen::Isometry3d> ground_truth_camera_from_object(const hit::Bundle& bundle,
                                                                 std::size_t i);

// Symmetry-aware ADD (metres), the mean over those of `frames` (indices into bundle.frames)
// with a ground-truth pose, of T_camera_from_object[j] applied to scale * v; none where no
// frame has one. The spans have the same length.
std::optional<double> mean_add_m(const hit::Bundle& bundle, const EvalObject& object,
                                 std::span<const std::size_t> frames,
                                 std::span<const Eigen::Isometry3d> T_camera_from_object,
                                 double scale);

}  // namespace copvk::eval
