#include "skinned_contact_regions.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "copvk/optim/geometry/mesh_normals.h"

namespace copvk {
namespace {

constexpr double kPadFacing = 0.3, kPalmFacing = 0.5, kDistalPalm = 0.6;

}  // namespace

std::vector<std::vector<std::uint32_t>> skinned_contact_regions(const SkinnedHandRest& hand) {
  const std::size_t V = hand.vertices.size() / 3;
  const std::vector<float> vf(hand.vertices.begin(), hand.vertices.end());
  const std::vector<float> normals = angle_weighted_normals(vf, hand.triangles);
  const auto normal = [&](std::size_t v) {
    return Eigen::Vector3d(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
  };
  const auto vertex = [&](std::size_t v) {
    return Eigen::Vector3d(hand.vertices[3 * v], hand.vertices[3 * v + 1],
                           hand.vertices[3 * v + 2]);
  };
  std::vector<std::vector<std::uint32_t>> regions(8);
  Eigen::Vector3d palmar = Eigen::Vector3d::Zero();
  for (int f = 0; f < 5; ++f) {
    const SkinnedHandRest::Finger& finger = hand.fingers[std::size_t(f)];
    // The pad faces the way the tip moves when the last joint flexes.
    Eigen::Vector3d tip = finger.last_joint;
    for (std::size_t v = 0; v < V; ++v)
      if (hand.bone[v] == finger.last_bone &&
          (vertex(v) - finger.last_joint).norm() > (tip - finger.last_joint).norm())
        tip = vertex(v);
    const Eigen::Vector3d pad = finger.flex_axis.cross(tip - finger.last_joint).normalized();
    if (f > 0) palmar += pad;  // the four fingers flex toward the palm's side
    for (std::size_t v = 0; v < V; ++v)
      if (hand.bone[v] == finger.last_bone && normal(v).dot(pad) > kPadFacing)
        regions[std::size_t(f)].push_back(static_cast<std::uint32_t>(v));
  }
  palmar.normalize();
  // Along the palm: from the wrist toward the middle finger's knuckle; across: toward the
  // index finger's.
  const Eigen::Vector3d along = (hand.middle_knuckle - hand.wrist).normalized();
  const Eigen::Vector3d across = (hand.index_knuckle - hand.ring_knuckle).normalized();
  const double middle_ring = 0.5 * (hand.middle_knuckle + hand.ring_knuckle).dot(across);
  double lo = 1e300, hi = -1e300;
  for (std::size_t v = 0; v < V; ++v)
    if (hand.bone[v] == hand.palm_bone) {
      lo = std::min(lo, vertex(v).dot(along));
      hi = std::max(hi, vertex(v).dot(along));
    }
  for (std::size_t v = 0; v < V; ++v) {
    if (hand.bone[v] != hand.palm_bone || normal(v).dot(palmar) <= kPalmFacing) continue;
    const double t = (vertex(v).dot(along) - lo) / (hi - lo);
    const int r = t < kDistalPalm ? 7 : (vertex(v).dot(across) > middle_ring ? 5 : 6);
    regions[std::size_t(r)].push_back(static_cast<std::uint32_t>(v));
  }
  return regions;
}

std::vector<int> dominant_bones(std::span<const double> weights, std::size_t bones) {
  std::vector<int> out(weights.size() / bones);
  for (std::size_t v = 0; v < out.size(); ++v) {
    const double* w = &weights[v * bones];
    out[v] = int(std::max_element(w, w + bones) - w);
  }
  return out;
}

}  // namespace copvk
