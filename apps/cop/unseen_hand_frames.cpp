#include "copvk/cop/unseen_hand_frames.h"

#include <map>
#include <optional>

#include "cop/eigen_pose.h"
#include "copvk/cop/segment_input.h"

namespace copvk::cop {
namespace {

// A run of consecutive unseen-hand frames; [lo, hi] is what is left to fit, `left` and `right`
// the poses next to it on either side.
struct Run {
  std::size_t lo = 0, hi = 0;
  std::optional<FramePoseGuess> left, right;
};

std::size_t earliest_segment(const Timeline& b, std::size_t i) {
  for (std::size_t s = 0; s < b.segments.size(); ++s)
    if (b.segments[s].first_index <= i && i <= b.segments[s].last_index) return s;
  return 0;
}

}  // namespace

std::vector<std::size_t> unseen_hand_frames(const Timeline& b) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < b.frames.size(); ++i) {
    bool unseen = false, posed = false;
    for (const Segment& s : b.segments) {
      if (i < s.first_index || i > s.last_index) continue;
      const bool has_frame =
          s.type == SegmentType::Static || camera_from_segment_frame(b, s, i).has_value();
      (has_frame ? posed : unseen) = true;
    }
    if (unseen && !posed) out.push_back(i);
  }
  return out;
}

std::vector<TrackedFrame> track_unseen_hand_frames(SegmentEnergies& energies, const Timeline& b,
                                                   const std::vector<PoseSample>& samples,
                                                   int render_size,
                                                   const MaskFitSettings& settings) {
  const std::vector<std::size_t> unseen = unseen_hand_frames(b);
  if (unseen.empty()) return {};
  std::map<std::int64_t, FramePose> by_number;
  for (FramePose& p : complete_poses(b, samples)) by_number[p.frame] = p;
  const auto posed = [&](std::size_t i) -> std::optional<FramePoseGuess> {
    const auto it = by_number.find(b.frames[i].number);
    if (it == by_number.end()) return std::nullopt;
    return FramePoseGuess{i, isometry(it->second.T_camera_from_object), it->second.scale};
  };

  std::vector<Run> runs;
  for (std::size_t k = 0; k < unseen.size(); ++k) {
    if (k == 0 || unseen[k] != unseen[k - 1] + 1) {
      Run r;
      r.lo = unseen[k];
      if (r.lo > 0) r.left = posed(r.lo - 1);
      runs.push_back(r);
    }
    runs.back().hi = unseen[k];
  }
  for (Run& r : runs)
    if (r.hi + 1 < b.frames.size()) r.right = posed(r.hi + 1);

  std::vector<TrackedFrame> out;
  for (;;) {
    // This round's frames: the next one in from each end of every run.
    std::vector<FramePoseGuess> starts;
    std::vector<std::pair<Run*, bool>> ends;  // the run, and whether from its left
    for (Run& r : runs) {
      if (r.lo > r.hi) continue;
      if (r.left) {
        starts.push_back(carried(b, *r.left, r.lo));
        ends.emplace_back(&r, true);
      }
      if (r.right && (!r.left || r.hi > r.lo)) {
        starts.push_back(carried(b, *r.right, r.hi));
        ends.emplace_back(&r, false);
      }
      if (!r.left && !r.right) r.lo = r.hi + 1;  // nothing to start from
    }
    if (starts.empty()) break;
    const std::vector<MaskFit> fits = fit_to_masks(energies, b, starts, render_size, settings);
    for (std::size_t k = 0; k < fits.size(); ++k) {
      const MaskFit& f = fits[k];
      if (f.has_mask) out.push_back({earliest_segment(b, f.pose.frame_index), f});
      Run& r = *ends[k].first;
      if (ends[k].second) {
        r.left = f.pose;
        ++r.lo;
      } else {
        r.right = f.pose;
        if (r.hi == r.lo)
          r.lo = r.hi + 1;
        else
          --r.hi;
      }
    }
  }
  return out;
}

}  // namespace copvk::cop
