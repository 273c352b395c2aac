#include "hit/fingertip_gaps.h"

#include <algorithm>
#include <limits>

#include "copvk/engine/error.h"
#include "hit/ground_truth_geometry.h"
#include "hit/hand_topology.h"

namespace copvk::hit {

std::map<std::string, std::vector<std::vector<double>>> fingertip_gaps(const Bundle& b) {
  const std::string name = b.directory.string();
  if (!b.ground_truth || b.ground_truth->hands.empty())
    fail_input(name + ": the bundle has no ground-truth hands (ground_truth.hands)");
  if (b.ground_truth->T_world_from_object.empty())
    fail_input(name + ": fingertip gaps need ground_truth.T_world_from_object");
  std::map<std::string, std::vector<std::vector<double>>> out;
  const MeshDistance surface = ground_truth_surface(b);
  for (const auto& [side, hand] : b.ground_truth->hands) {
    const auto track = b.hands.find(side);
    if (track == b.hands.end()) continue;
    const HandTopology& topology = track->second.topology;
    const long long largest = largest_index(topology);
    if (largest >= static_cast<long long>(hand.vertex_count))
      fail_input(name + ": hands." + side + ".topology names vertex " + std::to_string(largest) +
                 ", but ground_truth.hands." + side + " has " + std::to_string(hand.vertex_count) +
                 " vertices");
    const std::size_t tips =
        std::min<std::size_t>(topology.fingertip_regions, topology.contact_regions.size());
    auto& per_frame = out[side];
    for (std::size_t t = 0; t < b.frames.size(); ++t) {
      std::vector<double>& gaps = per_frame.emplace_back();
      const auto in_object = hand_in_object(b, hand, t);
      if (!in_object) continue;
      for (std::size_t r = 0; r < tips; ++r) {
        double gap = std::numeric_limits<double>::infinity();
        for (std::uint32_t v : topology.contact_regions[r]) {
          const Eigen::Vector3d p((*in_object)[3 * v], (*in_object)[3 * v + 1],
                                  (*in_object)[3 * v + 2]);
          gap = std::min(gap, surface.inside(p) ? 0.0 : surface.unsigned_distance(p));
        }
        if (!topology.contact_regions[r].empty()) gaps.push_back(gap);
      }
    }
  }
  return out;
}

GapSummary summarise_gaps(const std::vector<std::vector<double>>& gaps, std::size_t first,
                          std::size_t last, double touching_m) {
  GapSummary s;
  std::size_t regions = 0, touching = 0;
  double sum = 0;
  for (std::size_t t = first; t <= last && t < gaps.size(); ++t) {
    if (gaps[t].empty()) continue;
    ++s.frames;
    for (double g : gaps[t]) {
      sum += g;
      ++regions;
      touching += g <= touching_m;
    }
  }
  if (s.frames == 0) return s;
  s.mean_m = sum / double(regions);
  s.mean_touching = double(touching) / double(s.frames);
  return s;
}

}  // namespace copvk::hit
