#pragma once
// Contact regions for a skinned hand model that ships none, in the layout of docs/method.md,
// "Energies": thumb, index, middle, ring and pinky fingertip pads, then the distal palm under the
// index and middle fingers, under the ring and pinky fingers, and the proximal palm. A pad is the
// vertices bound mostly to a finger's last bone whose rest normals face the way that bone's joint
// flexes it; the palm areas are the palm-bound vertices whose normals face the palm's side (the
// way the four fingers flex), split at 60 % of the palm's length and between the middle and ring
// fingers. One rule for every model, so that their regions cover the same parts of a hand.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

struct SkinnedHandRest {
  std::span<const double> vertices;          // V x 3, rest pose
  std::span<const std::uint32_t> triangles;  // wound outwards
  std::vector<int> bone;                     // per vertex: the bone it is bound to most
  int palm_bone = 0;                         // the bone that carries the palm
  struct Finger {
    int last_bone = 0;
    Eigen::Vector3d last_joint;  // where the last bone turns
    Eigen::Vector3d flex_axis;   // positive rotation about it flexes the last bone
  };
  std::array<Finger, 5> fingers;  // thumb first
  // The wrist and the index, middle and ring fingers' knuckles (first joints).
  Eigen::Vector3d wrist, index_knuckle, middle_knuckle, ring_knuckle;
};

std::vector<std::vector<std::uint32_t>> skinned_contact_regions(const SkinnedHandRest& hand);

// Each vertex's bone of largest weight, from V x B dense weights.
std::vector<int> dominant_bones(std::span<const double> weights, std::size_t bones);

}  // namespace copvk
