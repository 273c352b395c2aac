#include "synth/timeline_plan.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "copvk/engine/error.h"
#include "hit/published_timelines.h"

namespace copvk::synth {
namespace {

using hit::SegmentType;

constexpr int kMinFrames = 2;        // a segment holds at least its two boundary frames
constexpr int kInsertedFrames = 12;  // an inserted pick-up or release

std::optional<SegmentType> type_named(const std::string& name) {
  if (name == "static") return SegmentType::Static;
  if (name == "unstable") return SegmentType::Unstable;
  if (name == "stable") return SegmentType::Stable;
  return std::nullopt;
}

// A segment's least length when the generator chooses it: a hand needs frames to reach, grip
// or let go (and to be seen doing it); a static segment only its boundary frames.
int least_frames(SegmentType type) { return type == SegmentType::Static ? kMinFrames : 8; }

// Splits `total_frames` over segments in proportion to `weights` above each one's least length,
// so that the timeline (boundaries shared) has exactly `total_frames` frames.
void distribute(std::vector<PlannedSegment>& segments, const std::vector<double>& weights,
                int total_frames) {
  const int n = static_cast<int>(segments.size());
  const int sum_lengths = total_frames + n - 1;
  int least = 0;
  for (const auto& s : segments) least += least_frames(s.type);
  if (sum_lengths < least)
    fail_input("synth: --frames " + std::to_string(total_frames) + " is too few for these " +
               std::to_string(n) + " segments: they need " + std::to_string(least - n + 1) +
               " (2 per static, 8 per hand segment, boundaries shared)");
  double weight_sum = 0;
  for (double w : weights) weight_sum += w;
  const int spare = sum_lengths - least;
  int assigned = 0;
  for (int i = 0; i < n; ++i) {
    segments[i].frames = least_frames(segments[i].type) +
                         static_cast<int>(std::floor(spare * weights[i] / weight_sum));
    assigned += segments[i].frames;
  }
  for (int i = 0; assigned < sum_lengths; i = (i + 1) % n, ++assigned) ++segments[i].frames;
}

}  // namespace

int timeline_frames(const std::vector<PlannedSegment>& segments) {
  int total = 1;
  for (const auto& s : segments) total += s.frames - 1;
  return total;
}

std::vector<PlannedSegment> parse_timeline_spec(const std::string& spec, int total_frames) {
  std::vector<PlannedSegment> segments;
  std::stringstream items(spec);
  std::string item;
  bool with_lengths = false, without_lengths = false;
  while (std::getline(items, item, ',')) {
    const auto colon = item.find(':');
    const std::string name = item.substr(0, colon);
    const auto type = type_named(name);
    if (!type)
      fail_input("synth: --timeline item \"" + item +
                 "\": expected static, unstable or stable, optionally with :FRAMES");
    PlannedSegment s;
    s.type = *type;
    if (colon != std::string::npos) {
      with_lengths = true;
      const std::string count = item.substr(colon + 1);
      std::size_t used = 0;
      int frames = 0;
      try {
        frames = std::stoi(count, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != count.size() || count.empty() || frames < kMinFrames || frames > 100000)
        fail_input("synth: --timeline item \"" + item +
                   "\": expected a length of 2 to 100000 frames after the colon");
      s.frames = frames;
    } else {
      without_lengths = true;
    }
    segments.push_back(s);
  }
  if (segments.empty()) fail_input("synth: --timeline is empty");
  if (with_lengths && without_lengths)
    fail_input("synth: --timeline: give a length for every segment or for none");
  if (without_lengths)
    distribute(segments, std::vector<double>(segments.size(), 1.0), total_frames);
  return segments;
}

std::vector<PlannedSegment> default_timeline(int total_frames) {
  std::vector<PlannedSegment> s(5);
  s[0].type = s[4].type = SegmentType::Static;
  s[1].type = s[3].type = SegmentType::Unstable;
  s[2].type = SegmentType::Stable;
  distribute(s, {0.18, 0.2, 0.3, 0.2, 0.12}, total_frames);
  return s;
}

std::vector<PlannedSegment> sample_timeline(const std::filesystem::path& file, int total_frames,
                                            Random& random, std::string* picked_name) {
  const auto timelines = hit::read_published_timelines(file);
  if (timelines.empty()) fail_input(file.string() + ": no timelines to sample from");
  const auto& t = timelines[random.below(timelines.size())];
  if (picked_name) *picked_name = t.name;
  std::vector<PlannedSegment> segments;
  std::vector<double> weights;
  for (const auto& seg : t.segments) {
    PlannedSegment s;
    s.type = seg.type;
    s.hand = seg.hand;
    segments.push_back(s);
    weights.push_back(double(seg.last - seg.first + 1));
  }
  // Keep the real relative lengths, but no more segments than the frames allow.
  const std::size_t most = std::max<std::size_t>(1, std::size_t(total_frames) / 8);
  if (segments.size() > most) {
    segments.resize(most);
    weights.resize(most);
  }
  distribute(segments, weights, total_frames);
  return segments;
}

std::vector<PlannedSegment> make_consistent(std::vector<PlannedSegment> in) {
  std::vector<PlannedSegment> out;
  bool held = !in.empty() && in.front().type == SegmentType::Stable;
  const auto insert = [&](Transition t, const std::optional<std::string>& hand) {
    PlannedSegment s;
    s.type = SegmentType::Unstable;
    s.frames = kInsertedFrames;
    s.transition = t;
    s.hand = hand;
    out.push_back(s);
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    PlannedSegment s = in[i];
    const bool next_stable = i + 1 < in.size() && in[i + 1].type == SegmentType::Stable;
    switch (s.type) {
      case SegmentType::Static:
        if (held) insert(Transition::Release, out.empty() ? std::nullopt : out.back().hand);
        held = false;
        break;
      case SegmentType::Stable:
        if (!held) insert(Transition::PickUp, s.hand);
        held = true;
        break;
      case SegmentType::Unstable:
        if (held)
          s.transition = next_stable ? Transition::Regrasp : Transition::Release;
        else
          s.transition = next_stable ? Transition::PickUp : Transition::Nudge;
        held = s.transition == Transition::PickUp || s.transition == Transition::Regrasp;
        break;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace copvk::synth
