#pragma once
// The WebXR generic hand (the skinned glTF hands of the W3C WebXR input profiles): 25 joints in
// the order of WebXR Hand Input (wrist; then per digit, thumb first, its metacarpal, phalanges and
// tip; the thumb has no intermediate phalanx), each with its rest transform and inverse bind
// matrix, and a mesh skinned to them (up to four joints a vertex). A joint's -z points along its
// bone toward the fingertip and +y away from the palm. Posed with 20 angles, four per digit in
// the layout of umetrack_hand.h (thumb first): flexion and abduction at the digit's first moving
// joint (the thumb's metacarpal, the fingers' knuckles), then flexion at the next two; positive
// flexion curls toward the palm. A joint turns about its own rest axes, carrying the joints after
// it; vertices follow by linear blend skinning. The mesh shows one side (`right_hand`); the other
// side mirrors the model frame's x axis (and the triangles' winding), as UmeTrack's model does.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/hands/hand_mesh.h"

namespace copvk {

struct WebXrHandModel {
  static constexpr int kJoints = 25, kAngles = 20;
  std::array<std::array<double, 16>, kJoints> rest{};          // row-major, model frame
  std::array<std::array<double, 16>, kJoints> inverse_bind{};  // row-major
  std::vector<double> mesh_vertices;                           // V x 3, metres, bind pose
  std::vector<std::uint32_t> mesh_triangles;                   // F x 3, wound outwards
  std::vector<std::array<std::uint32_t, 4>> skin_joints;       // per vertex, joint numbers
  std::vector<std::array<double, 4>> skin_weights;             // per vertex, summing to 1
  bool right_hand = true;                                      // the side the mesh shows
  std::size_t vertex_count() const { return mesh_vertices.size() / 3; }
};

// Joint limits of the 20 angles (radians, [lower, upper]): a human hand's range of motion,
// since the glTF files carry none.
const std::array<std::array<double, 2>, WebXrHandModel::kAngles>& webxr_joint_limits();

// Whether the model's mesh is a right hand, from its joints: the thumb lies on the side that
// the fingers' direction crossed with the palm's normal points to on a right hand.
bool webxr_mesh_is_right_hand(const WebXrHandModel& model);

// Posed vertices, V x 3, in the frame `T_world_from_model` maps into (row-major 4x4).
std::vector<double> pose_webxr_hand(const WebXrHandModel& model, std::span<const double> angles,
                                    const std::array<double, 16>& T_world_from_model,
                                    bool right_hand);

// The triangles, wound outwards for the given side.
std::vector<std::uint32_t> webxr_hand_triangles(const WebXrHandModel& model, bool right_hand);

// Contact regions by the rule umetrack_contact_regions follows; the same indices serve both
// sides.
std::vector<std::vector<std::uint32_t>> webxr_contact_regions(const WebXrHandModel& model);

// The vertices each digit moves (bound to it with more than half their weight), thumb first.
std::array<std::vector<std::uint32_t>, 5> webxr_digit_vertices(const WebXrHandModel& model);

}  // namespace copvk
