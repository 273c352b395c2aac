#pragma once
// A bundle's exact hands in the object's frame, and the object surface they are measured
// against: what contact sets and fingertip gaps are computed from.
#include <cstddef>
#include <optional>
#include <vector>

#include "copvk/optim/geometry/mesh_distance.h"
#include "hit/bundle.h"

namespace copvk::hit {

// ground_truth.object_mesh (else object.mesh), in metres.
MeshDistance ground_truth_surface(const Bundle& bundle);

// The hand's vertices at `frame` (xyz, metres) in the object's frame, through the ground-truth
// object pose and camera (ground_truth.T_world_from_camera, else the frame's); nullopt where
// either is unknown.
std::optional<std::vector<double>> hand_in_object(const Bundle& bundle, const GroundTruthHand& hand,
                                                  std::size_t frame);

}  // namespace copvk::hit
