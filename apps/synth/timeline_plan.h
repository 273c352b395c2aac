#pragma once
// The generator's timeline: segment types and lengths, from a spec, the default, or sampled from
// a published timeline file; then made physically consistent (an object can only be held after
// a pick-up and only rest after a release).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hit/bundle.h"
#include "synth/random.h"

namespace copvk::synth {

// What happens in an unstable segment, decided by what comes before and after it.
enum class Transition { None, PickUp, Release, Nudge, Regrasp };

struct PlannedSegment {
  hit::SegmentType type = hit::SegmentType::Static;
  int frames = 0;  // including the first, which it shares with the previous segment
  Transition transition = Transition::None;
  std::optional<std::string> hand;  // from a published timeline, where it says
};

// "static:30,unstable:20,stable:60" (lengths in frames, >= 2) or "static,unstable,stable"
// (lengths split from `total_frames`). Throws copvk::Error (InvalidInput) naming the item.
std::vector<PlannedSegment> parse_timeline_spec(const std::string& spec, int total_frames);
// Static -> Unstable -> Stable -> Unstable -> Static over `total_frames`.
std::vector<PlannedSegment> default_timeline(int total_frames);
// One timeline of a published file, picked at random: its segment types and relative lengths,
// scaled to `total_frames`, and its hand sides.
std::vector<PlannedSegment> sample_timeline(const std::filesystem::path& file, int total_frames,
                                            Random& random, std::string* picked_name);
// Inserts the pick-ups and releases a sequence lacks and names each unstable segment's
// transition. A timeline that starts with a stable segment starts with the object in the hand.
std::vector<PlannedSegment> make_consistent(std::vector<PlannedSegment> segments);
// Frames of the whole timeline (segments share their boundary frames).
int timeline_frames(const std::vector<PlannedSegment>& segments);

}  // namespace copvk::synth
