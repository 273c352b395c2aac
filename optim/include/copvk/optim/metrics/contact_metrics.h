#pragma once
// Hand-object contact metrics of docs/method.md ("Metrics"): in-contact sets, their IoU, the
// stable contact agreement (SCA) over a segment, and the paper's stable-grasp extraction
// (eq. 1).
#include <cstdint>
#include <span>
#include <vector>

#include "copvk/optim/geometry/mesh_distance.h"

namespace copvk {

using ContactSet = std::vector<std::uint32_t>;  // hand vertex indices, ascending

// docs/method.md, "Metrics": hand vertices within 1 cm of the object surface, penetration
// included.
constexpr double kContactDistance = 0.01;

// Hand vertices (xyz, the object's frame and units of `object`) whose signed distance to the
// object is at most `threshold`. For an open mesh "inside" is the generalized winding number's
// (mesh_distance.h): a point in a mostly enclosed pocket counts as inside.
ContactSet contact_set(const MeshDistance& object, std::span<const double> hand_vertices,
                       double threshold = kContactDistance);

// |a ∩ b| / |a ∪ b| of two ascending sets; 0 when either is empty (the empty-set rule of
// docs/method.md, "Metrics": an empty set gives a zero row and column, the diagonal included).
double contact_iou(const ContactSet& a, const ContactSet& b);

// SCA: the mean of the T x T matrix of contact_iou, diagonal included.
double stable_contact_agreement(std::span<const ContactSet> sets);

struct FrameRange {
  std::size_t first = 0, last = 0;  // inclusive
  bool operator==(const FrameRange&) const = default;
};

// Paper eq. 1: within each maximal run of frames with a non-empty contact set, the longest
// [l, r] in which every pair of frames has contact_iou > tau (the earliest among equally long
// ones). A sweep: each r extends the window ending at r - 1, checking r against its frames from
// the newest back and dropping the oldest up to the first failure, so each pair is checked at
// most once and the cost is the sum of the window lengths.
std::vector<FrameRange> stable_grasps(std::span<const ContactSet> sets, double tau = 0.5);

}  // namespace copvk
