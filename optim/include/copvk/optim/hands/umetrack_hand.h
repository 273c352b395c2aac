#pragma once
// UmeTrack's hand model (the hands of HOT3D), posed as UmeTrack and the HOT3D loaders pose it:
// 20 joint angles, each a rotation about its axis through its rest position (wrist frame);
// per finger (4 angles) the first two compose into its first bone, giving 17 bone frames
// (root, wrist, 3 per finger); vertices by linear blend skinning of their dense weights; the
// whole under the wrist transform. The model is a left hand: a right hand mirrors the wrist
// frame's x axis (and, for outward normals, the triangles' winding).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/hands/hand_mesh.h"

namespace copvk {

struct UmeTrackModel {
  static constexpr int kAngles = 20, kFrames = 17;
  std::vector<std::array<double, 3>> joint_rotation_axes;   // >= 20, unit
  std::vector<std::array<double, 3>> joint_rest_positions;  // >= 20, metres, wrist frame
  std::vector<std::array<double, 2>> joint_limits;          // radians, per joint; may be empty
  std::vector<double> mesh_vertices;                        // V x 3, metres, wrist frame
  std::vector<std::uint32_t> mesh_triangles;                // F x 3
  std::vector<double> dense_bone_weights;                   // V x 17
  std::size_t vertex_count() const { return mesh_vertices.size() / 3; }
};

// The 17 bone transforms (row-major 4x4, wrist frame) for `joint_angles` (the first 20 used).
std::vector<std::array<double, 16>> umetrack_bone_transforms(const UmeTrackModel& model,
                                                             std::span<const double> joint_angles);

// Posed vertices, V x 3, in the frame `T_world_from_wrist` maps into.
std::vector<double> pose_umetrack(const UmeTrackModel& model, std::span<const double> joint_angles,
                                  const std::array<double, 16>& T_world_from_wrist,
                                  bool right_hand);

// The triangles, wound outwards for the given side.
std::vector<std::uint32_t> umetrack_triangles(const UmeTrackModel& model, bool right_hand);

// Contact regions in the layout of docs/method.md, "Energies" (thumb, index, middle, ring,
// pinky fingertip pads, then the distal palm under the index and middle fingers, under the ring
// and pinky fingers, and the proximal palm), derived from the model since UmeTrack ships none:
// a pad is the vertices bound mostly to a finger's last bone whose rest normals face the way
// that bone's joint flexes it; the palm areas are the palm-bound vertices whose normals face the
// palm's side (the way the fingers flex), split at 60 % of the palm's length and between the
// middle and ring fingers. The same indices serve both sides.
std::vector<std::vector<std::uint32_t>> umetrack_contact_regions(const UmeTrackModel& model);

// The posed hand in the frame `T_world_from_wrist` maps into, as every hand model gives it.
HandMesh umetrack_hand_mesh(const UmeTrackModel& model, std::span<const double> joint_angles,
                            const std::array<double, 16>& T_world_from_wrist, bool right_hand);

}  // namespace copvk
