#include "copvk/cop/frame_poses.h"

#include <algorithm>
#include <map>

#include "cop/rigid.h"
#include "copvk/engine/error.h"

namespace copvk::cop {
namespace {

struct Frames {
  const Timeline& b;
  const HandTrack* hand_of(std::size_t segment) const {
    const auto& s = b.segments[segment];
    if (!s.hand) return nullptr;
    auto it = b.hands.find(*s.hand);
    return it == b.hands.end() ? nullptr : &it->second;
  }
  std::optional<Matrix4> hand_pose(std::size_t segment, std::size_t f) const {
    const HandTrack* h = hand_of(segment);
    if (!h || !h->T_camera_from_hand[f]) return std::nullopt;
    return *h->T_camera_from_hand[f];
  }
  std::optional<Matrix4> camera_pose(std::size_t f) const {
    return b.frames[f].T_world_from_camera;
  }
};

FramePose record(const Frames& fr, std::size_t f, std::size_t segment, const Matrix4& camera_pose,
                 double scale, bool optimised, bool mask_only = false) {
  FramePose p;
  p.frame = fr.b.frames[f].number;
  p.segment = segment;
  p.optimised = optimised;
  p.mask_only = mask_only;
  p.scale = scale;
  p.T_camera_from_object = camera_pose;
  const auto world = fr.camera_pose(f);
  p.T_world_from_object = world ? multiply(*world, camera_pose) : camera_pose;
  if (const auto hand = fr.hand_pose(segment, f))
    p.T_hand_from_object = multiply(inverse_rigid(*hand), camera_pose);
  return p;
}

Matrix4 between(const Frames& fr, std::size_t segment, std::size_t f, const PoseSample& a,
                const PoseSample& b, double w) {
  const auto ha = fr.hand_pose(segment, a.frame_index), hb = fr.hand_pose(segment, b.frame_index),
             hf = fr.hand_pose(segment, f);
  if (ha && hb && hf) {
    const Matrix4 in_hand =
        interpolate_rigid(multiply(inverse_rigid(*ha), a.T_camera_from_object),
                          multiply(inverse_rigid(*hb), b.T_camera_from_object), w);
    return multiply(*hf, in_hand);
  }
  const auto wa = fr.camera_pose(a.frame_index), wb = fr.camera_pose(b.frame_index),
             wf = fr.camera_pose(f);
  if (wa && wb && wf) {
    const Matrix4 in_world = interpolate_rigid(multiply(*wa, a.T_camera_from_object),
                                               multiply(*wb, b.T_camera_from_object), w);
    return multiply(inverse_rigid(*wf), in_world);
  }
  return interpolate_rigid(a.T_camera_from_object, b.T_camera_from_object, w);
}

}  // namespace

std::vector<FramePose> complete_poses(const Timeline& timeline,
                                      const std::vector<PoseSample>& samples) {
  const Frames fr{timeline};
  std::map<std::size_t, std::vector<PoseSample>> by_segment;
  for (const PoseSample& s : samples) {
    if (s.segment >= timeline.segments.size() ||
        s.frame_index < timeline.segments[s.segment].first_index ||
        s.frame_index > timeline.segments[s.segment].last_index)
      fail_input("poses: a sample of frame index " + std::to_string(s.frame_index) +
                 " lies outside its segment " + std::to_string(s.segment));
    by_segment[s.segment].push_back(s);
  }
  std::map<std::size_t, FramePose> out;  // by frame index
  for (std::size_t si = 0; si < timeline.segments.size(); ++si) {
    auto it = by_segment.find(si);
    if (it == by_segment.end())
      fail_input("poses: segment " + std::to_string(si) + " (" +
                 segment_type_name(timeline.segments[si].type) + " " +
                 std::to_string(timeline.segments[si].first) + "-" +
                 std::to_string(timeline.segments[si].last) + ") has no optimised frame");
    auto& seg_samples = it->second;
    std::sort(seg_samples.begin(), seg_samples.end(),
              [](const auto& a, const auto& b) { return a.frame_index < b.frame_index; });
    const auto& seg = timeline.segments[si];
    std::size_t next = 0;  // first sample at or after f
    for (std::size_t f = seg.first_index; f <= seg.last_index; ++f) {
      while (next < seg_samples.size() && seg_samples[next].frame_index < f) ++next;
      FramePose p;
      if (next < seg_samples.size() && seg_samples[next].frame_index == f) {
        p = record(fr, f, si, seg_samples[next].T_camera_from_object, seg_samples[next].scale, true,
                   seg_samples[next].mask_only);
      } else if (next == 0 || next == seg_samples.size()) {
        const PoseSample& s = seg_samples[next == 0 ? 0 : next - 1];
        p = record(fr, f, si, between(fr, si, f, s, s, 0), s.scale, false);
      } else {
        const PoseSample &a = seg_samples[next - 1], &b = seg_samples[next];
        const double w =
            double(timeline.frames[f].number - timeline.frames[a.frame_index].number) /
            double(timeline.frames[b.frame_index].number - timeline.frames[a.frame_index].number);
        p = record(fr, f, si, between(fr, si, f, a, b, w), (1 - w) * a.scale + w * b.scale, false);
      }
      auto existing = out.find(f);
      if (existing == out.end() || (!existing->second.optimised && p.optimised)) out[f] = p;
    }
  }
  std::vector<FramePose> poses;
  for (auto& [f, p] : out) poses.push_back(p);
  return poses;
}

}  // namespace copvk::cop
