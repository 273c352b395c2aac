#pragma once
// The authors' published timeline files (EPIC-HIT, HOT3D-HIT): a JSON list of
// {timeline_name, cat, total_start, total_end, segments: [{st, ed, side, ref}]} with `ed`
// inclusive and `ref` one of scene_static, scene_dynamic, inhand. Read into copvk's segment
// lists (docs/format.md) by explicit rules for the files' quirks (docs/format.md, "Published
// timelines").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hit/bundle.h"

namespace copvk::hit {

struct TimelineSegment {
  SegmentType type = SegmentType::Static;
  std::int64_t first = 0, last = 0;  // inclusive
  std::optional<std::string> hand;   // left / right; none for static, or where unknown
  bool hand_inferred = false;        // taken from the neighbouring stable grasp
};

struct PublishedTimeline {
  std::string name, category;
  std::int64_t total_start = 0, total_end = 0;
  std::vector<TimelineSegment> segments;
};

// What the rules changed, over all timelines of a file.
struct TimelineAdjustments {
  std::size_t inverted_dropped = 0;   // st > ed
  std::size_t contained_dropped = 0;  // inside the previous segment (overlapping grasps)
  std::size_t overlaps_trimmed = 0;   // started before the previous one ended
  std::size_t gaps = 0;               // frames between two segments that belong to neither
  std::size_t hands_inferred = 0;     // hand segments with side null, given a neighbour's
  std::size_t hands_unknown = 0;      // hand segments with side null and no stable neighbour
};

std::vector<PublishedTimeline> read_published_timelines(const std::filesystem::path& file,
                                                        TimelineAdjustments* adjustments = nullptr);

}  // namespace copvk::hit
