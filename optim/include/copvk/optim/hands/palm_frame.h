#pragma once
// A hand frame defined by the hand's own surface rather than by a hand model's wrist convention,
// so that an object-in-hand pose means the same grasp whichever model gave the hand: origin at
// the palm's centre (the mean of the palm regions' centroids), z the palm's outward normal (the
// normal of the plane fitted to the palm regions, turned the way their vertex normals face), x
// toward the fingertips (from the origin to the mean of the fingertip regions' centroids, made
// orthogonal to z), y = z x x. Each region counts once, however densely a model samples it. It
// needs only what every hand in a bundle declares: contact regions, fingertips first, then palm
// areas, and outward normals. On copvk's hand, the same surface meshed four times as finely
// moves it by 0.2 degrees and 0.06 mm; closing the fingers from open to a power grasp turns it
// by 6 degrees about the palm's normal (tests/test_palm_frame.cpp).
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>

namespace copvk {

// `positions` and `normals`: the contact vertices (C x 3, xyz each) of one frame in the hand
// frame, regions concatenated in order, region r at [offsets[r], offsets[r + 1]). Returns
// T_hand_from_palm, or nullopt where the regions cannot define it (no palm region, an empty
// region, or the fingertips along the palm's normal).
std::optional<Eigen::Isometry3d> palm_frame(std::span<const float> positions,
                                            std::span<const float> normals,
                                            std::span<const std::uint32_t> region_offsets,
                                            std::uint32_t fingertip_regions);

}  // namespace copvk
