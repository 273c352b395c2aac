#include "hit/published_timelines.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"
#include "hit/json_fields.h"

namespace copvk::hit {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::optional<SegmentType> type_of(const std::string& ref) {
  if (ref == "scene_static") return SegmentType::Static;
  if (ref == "scene_dynamic") return SegmentType::Unstable;
  if (ref == "inhand") return SegmentType::Stable;
  return std::nullopt;
}

// The rules, in order: drop inverted segments; order by start; drop a segment that lies
// inside the previous one; start a segment that overlaps the previous one on the previous
// one's last frame; give a hand segment without a side the side of the stable grasp after it,
// else of the one before it.
void apply_rules(std::vector<TimelineSegment>& raw, TimelineAdjustments& adj) {
  const auto inverted = std::remove_if(raw.begin(), raw.end(),
                                       [](const TimelineSegment& s) { return s.first > s.last; });
  adj.inverted_dropped += static_cast<std::size_t>(raw.end() - inverted);
  raw.erase(inverted, raw.end());
  std::stable_sort(raw.begin(), raw.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.last < b.last;
  });
  std::vector<TimelineSegment> out;
  for (TimelineSegment s : raw) {
    if (!out.empty()) {
      const TimelineSegment& p = out.back();
      if (s.last <= p.last) {
        ++adj.contained_dropped;
        continue;
      }
      if (s.first < p.last) {
        s.first = p.last;
        ++adj.overlaps_trimmed;
      } else if (s.first > p.last + 1) {
        ++adj.gaps;
      }
    }
    out.push_back(s);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    TimelineSegment& s = out[i];
    if (s.type == SegmentType::Static || s.hand) continue;
    const auto stable_side = [&](std::size_t j) -> std::optional<std::string> {
      if (j >= out.size() || out[j].type != SegmentType::Stable) return std::nullopt;
      return out[j].hand;
    };
    s.hand = stable_side(i + 1);
    if (!s.hand && i > 0) s.hand = stable_side(i - 1);
    s.hand_inferred = s.hand.has_value();
    ++(s.hand ? adj.hands_inferred : adj.hands_unknown);
  }
  raw = std::move(out);
}

}  // namespace

std::vector<PublishedTimeline> read_published_timelines(const fs::path& file,
                                                        TimelineAdjustments* adjustments) {
  const json doc = read_json_file(file, "timeline file");
  Problems problems;
  JsonFields f(problems, file);
  if (!doc.is_array()) {
    f.problem("", "expected a list of timelines, got " + describe(doc));
    problems.throw_if_any("invalid timeline file");
  }
  TimelineAdjustments adj;
  std::vector<PublishedTimeline> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const std::string at = index_path("", i);
    const json& t = doc[i];
    if (!t.is_object()) {
      f.problem(at, "expected a timeline object, got " + describe(t));
      continue;
    }
    PublishedTimeline tl;
    tl.name = f.string(t, "timeline_name", at).value_or("");
    tl.category = f.string(t, "cat", at).value_or("");
    tl.total_start = f.integer(t, "total_start", at).value_or(0);
    tl.total_end = f.integer(t, "total_end", at).value_or(0);
    const json* segments = f.member(t, "segments", at, true);
    if (!segments) continue;
    if (!segments->is_array()) {
      f.problem(at + ".segments", "expected a list, got " + describe(*segments));
      continue;
    }
    for (std::size_t j = 0; j < segments->size(); ++j) {
      const std::string sat = index_path(at + ".segments", j);
      const json& s = (*segments)[j];
      TimelineSegment seg;
      const auto st = f.integer(s, "st", sat), ed = f.integer(s, "ed", sat);
      const auto ref = f.string(s, "ref", sat);
      const json* side = f.member(s, "side", sat, true);
      if (!st || !ed || !ref || !side) continue;
      const auto type = type_of(*ref);
      if (!type) {
        f.problem(sat + ".ref",
                  "expected scene_static, scene_dynamic or inhand, got \"" + *ref + "\"");
        continue;
      }
      seg.type = *type;
      seg.first = *st;
      seg.last = *ed;
      if (side->is_string() && (*side == "left" || *side == "right")) {
        if (seg.type != SegmentType::Static) seg.hand = side->get<std::string>();
      } else if (!side->is_null()) {
        f.problem(sat + ".side", "expected \"left\", \"right\" or null, got " + describe(*side));
        continue;
      }
      tl.segments.push_back(seg);
    }
    apply_rules(tl.segments, adj);
    out.push_back(std::move(tl));
  }
  problems.throw_if_any("invalid timeline file");
  if (adjustments) *adjustments = adj;
  return out;
}

}  // namespace copvk::hit
