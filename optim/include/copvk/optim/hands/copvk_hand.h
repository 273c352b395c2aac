#pragma once
// copvk's own hand: a procedurally built, freely licensed, skinned hand (docs/design.md,
// "copvk's own hand"). One closed genus-0 mesh (a lofted palm with five tubes for the digits),
// 16 joints in MANO's order, linear blend skinning of sparse weights.
//
// Hand frame (metres): the origin is the wrist joint. For the RIGHT hand +x points from the
// wrist toward the middle finger's knuckle (MCP), -z is the palm normal (palmar side at -z,
// back of the hand at +z), so the thumb is on the +y side. The LEFT hand is the exact mirror
// across the x-z plane (y -> -y, triangles rewound to stay outward), and the same theta gives the
// mirrored pose.
//
// Joints (MANO's order): 0 wrist (root, never articulated), 1-3 index MCP/PIP/DIP, 4-6 middle,
// 7-9 pinky, 10-12 ring, 13-15 thumb CMC/MCP/IP.
//
// Each joint has a rest frame F_j (a rotation) whose columns are its anatomical axes: x along the
// bone toward the tip, y the flexion axis, z = x × y the abduction axis. Fingers: positive
// flexion curls toward the palm, positive abduction turns toward the thumb, positive twist turns
// the palmar side toward the thumb. Thumb: positive flexion turns it toward its pad (at the CMC:
// forward across the front of the palm toward the index), positive CMC abduction away from the
// index and out of the palm's plane, twist about the metacarpal.
//
// Articulation theta (45 values): for joint j = 1..15, theta[3(j-1) .. 3(j-1)+2] is the
// axis-angle vector (twist about local x, flexion about local y, abduction about local z) in the
// joint's rest frame. Posed transforms:
//   G_0 = I,
//   G_j = G_parent(j) * T(F_p^T (J_j - J_p)) * (F_p^T F_j) * exp([s * theta_j]x),
// with J_j the rest joint position, and s = (1, 1, 1) for the right hand. The left hand's frames
// are the right's mirrored (M F_j M, M = diag(1, -1, 1)); since a mirror maps a rotation vector w
// to -M w, it uses s = (-1, 1, -1), which gives every theta component the same anatomical meaning
// in both hands. Vertices: v' = sum_j w_j G_j A_j^-1 v, A_j = [F_j | J_j] the rest transform.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/hands/hand_mesh.h"

namespace copvk {

enum class HandSide { Left, Right };

// Up to four (joint, weight) pairs; unused slots have weight 0. The weights sum to 1.
struct SkinWeights {
  std::array<std::uint32_t, 4> joint{};
  std::array<double, 4> weight{};
};

struct CopvkHandModel {
  static constexpr int kJoints = 16, kPose = 45, kRegions = 8;
  HandSide side = HandSide::Right;
  std::vector<double> rest_vertices;                             // V x 3, metres, hand frame
  std::vector<std::uint32_t> faces;                              // F x 3, outward
  std::array<std::array<double, 3>, kJoints> joint_positions{};  // rest, hand frame
  std::array<int, kJoints> parents{};                            // -1 for the wrist
  // Rest frames, row-major 3x3 rotations whose columns are the local (x, y, z) axes.
  std::array<std::array<double, 9>, kJoints> joint_frames{};
  std::vector<SkinWeights> skin;  // one per vertex
  // Thumb, index, middle, ring, pinky fingertip pads; distal palm under the index and middle
  // knuckles; distal palm under the ring and pinky knuckles; thenar and proximal palm.
  std::vector<std::vector<std::uint32_t>> contact_regions;
  std::array<std::uint32_t, 5> tip_vertices{};  // thumb, index, middle, ring, pinky
  std::array<double, kPose> theta_min{}, theta_max{};
  std::size_t vertex_count() const { return rest_vertices.size() / 3; }
};

CopvkHandModel make_copvk_hand(HandSide side);

// G_j for every joint, row-major 4x4, hand frame. Throws copvk::Error (InvalidInput) unless
// theta has 45 finite values.
std::vector<std::array<double, 16>> copvk_hand_joint_transforms(const CopvkHandModel& model,
                                                                std::span<const double> theta45);

// The posed mesh (hand frame) with normals and contact regions. Throws copvk::Error
// (InvalidInput) unless theta has 45 finite values.
HandMesh pose_copvk_hand(const CopvkHandModel& model, std::span<const double> theta45);

// The posed mesh's vertices alone (V x 3, metres, hand frame), without the normals that cost
// most of pose_copvk_hand. Throws as pose_copvk_hand does.
std::vector<double> pose_copvk_hand_vertices(const CopvkHandModel& model,
                                             std::span<const double> theta45);

// theta with every component clamped to [theta_min, theta_max]. Throws copvk::Error
// (InvalidInput) unless theta has 45 finite values.
std::vector<double> clamp_to_limits(const CopvkHandModel& model, std::span<const double> theta45);

// Named poses (within the limits) for synthetic data.
std::vector<double> copvk_hand_pose_open();  // relaxed, slightly curved
// closure 0: the open pose; 1: a cylinder power grasp around an object about 7.5 cm across.
// Throws copvk::Error (InvalidInput) unless closure is in [0, 1].
std::vector<double> copvk_hand_pose_power_grasp(double closure);

}  // namespace copvk
