#include "hit/grasp_timeline.h"

#include <algorithm>

#include "copvk/engine/error.h"
#include "hit/ground_truth_geometry.h"

namespace copvk::hit {
namespace {

struct Grasp {
  FrameRange range;
  std::string side;
  std::size_t length() const { return range.last - range.first + 1; }
};

}  // namespace

std::map<std::string, std::vector<ContactSet>> ground_truth_contacts(const Bundle& b) {
  const std::string name = b.directory.string();
  if (!b.ground_truth || b.ground_truth->hands.empty())
    fail_input(name + ": the bundle has no ground-truth hands (ground_truth.hands)");
  const GroundTruth& gt = *b.ground_truth;
  std::map<std::string, std::vector<ContactSet>> out;
  std::optional<MeshDistance> surface;
  for (const auto& [side, hand] : gt.hands) {
    if (!hand.contacts.empty()) {
      out[side] = hand.contacts;
      continue;
    }
    if (gt.T_world_from_object.empty())
      fail_input(name + ": ground_truth.hands." + side +
                 " has no contacts, and without ground_truth.T_world_from_object they cannot be "
                 "computed");
    if (!surface) surface.emplace(ground_truth_surface(b));
    std::vector<ContactSet>& sets = out[side];
    for (std::size_t t = 0; t < b.frames.size(); ++t) {
      const auto in_object = hand_in_object(b, hand, t);
      sets.push_back(in_object ? contact_set(*surface, *in_object) : ContactSet{});
    }
  }
  return out;
}

std::vector<Segment> grasp_timeline(const Bundle& b,
                                    const std::map<std::string, std::vector<ContactSet>>& contacts,
                                    double tau) {
  const std::size_t F = b.frames.size();
  std::vector<Grasp> found;
  for (const auto& [side, sets] : contacts)
    for (const FrameRange& r : stable_grasps(sets, tau)) found.push_back({r, side});
  std::stable_sort(found.begin(), found.end(),
                   [](const Grasp& a, const Grasp& c) { return a.length() > c.length(); });
  std::vector<Grasp> kept;
  for (const Grasp& g : found) {
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Grasp& k) {
      return g.range.first <= k.range.last && k.range.first <= g.range.last;
    });
    if (!overlaps) kept.push_back(g);
  }
  std::sort(kept.begin(), kept.end(),
            [](const Grasp& a, const Grasp& c) { return a.range.first < c.range.first; });

  // Per frame: the kept grasp it lies in, if any, and the hands touching the object.
  std::vector<int> grasp_at(F, -1);
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (std::size_t t = kept[k].range.first; t <= kept[k].range.last; ++t) grasp_at[t] = int(k);
  const auto touching = [&](std::size_t t, const std::string& side) {
    const auto it = contacts.find(side);
    return it != contacts.end() && t < it->second.size() && !it->second[t].empty();
  };
  const auto touched = [&](std::size_t t) { return touching(t, "left") || touching(t, "right"); };

  std::vector<Segment> out;
  for (std::size_t t = 0; t < F;) {
    Segment s;
    std::size_t end = t;
    if (grasp_at[t] >= 0) {
      s.type = SegmentType::Stable;
      s.hand = kept[grasp_at[t]].side;
      end = kept[grasp_at[t]].range.last;
    } else {
      const bool contact = touched(t);
      while (end + 1 < F && grasp_at[end + 1] < 0 && touched(end + 1) == contact) ++end;
      s.type = contact ? SegmentType::Unstable : SegmentType::Static;
      if (contact) {
        std::size_t left = 0, right = 0;
        for (std::size_t u = t; u <= end; ++u) {
          left += touching(u, "left");
          right += touching(u, "right");
        }
        s.hand = left > right ? "left" : "right";
      }
    }
    s.first_index = t;
    s.last_index = end;
    s.first = b.frames[t].number;
    s.last = b.frames[end].number;
    out.push_back(s);
    t = end + 1;
  }
  return out;
}

nlohmann::json segments_json(const std::vector<Segment>& segments) {
  nlohmann::json out = nlohmann::json::array();
  for (const Segment& s : segments)
    out.push_back({{"type", segment_type_name(s.type)},
                   {"first", s.first},
                   {"last", s.last},
                   {"hand", s.hand ? nlohmann::json(*s.hand) : nlohmann::json(nullptr)}});
  return out;
}

}  // namespace copvk::hit
