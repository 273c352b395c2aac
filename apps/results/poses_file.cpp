#include "results/poses_file.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"
#include "io/atomic_file.h"
#include "results/rigid.h"

namespace copvk::results {

using hit::Matrix4;

namespace {

struct Frames {
  const hit::Bundle& b;
  const hit::HandTrack* hand_of(std::size_t segment) const {
    const auto& s = b.segments[segment];
    if (!s.hand) return nullptr;
    auto it = b.hands.find(*s.hand);
    return it == b.hands.end() ? nullptr : &it->second;
  }
  std::optional<Matrix4> hand_pose(std::size_t segment, std::size_t f) const {
    const hit::HandTrack* h = hand_of(segment);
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

nlohmann::json matrix_json(const Matrix4& m) { return std::vector<double>(m.begin(), m.end()); }

}  // namespace

std::vector<FramePose> complete_poses(const hit::Bundle& bundle,
                                      const std::vector<PoseSample>& samples) {
  const Frames fr{bundle};
  std::map<std::size_t, std::vector<PoseSample>> by_segment;
  for (const PoseSample& s : samples) {
    if (s.segment >= bundle.segments.size() ||
        s.frame_index < bundle.segments[s.segment].first_index ||
        s.frame_index > bundle.segments[s.segment].last_index)
      fail_input("poses: a sample of frame index " + std::to_string(s.frame_index) +
                 " lies outside its segment " + std::to_string(s.segment));
    by_segment[s.segment].push_back(s);
  }
  std::map<std::size_t, FramePose> out;  // by frame index
  for (std::size_t si = 0; si < bundle.segments.size(); ++si) {
    auto it = by_segment.find(si);
    if (it == by_segment.end())
      fail_input("poses: segment " + std::to_string(si) + " (" +
                 hit::segment_type_name(bundle.segments[si].type) + " " +
                 std::to_string(bundle.segments[si].first) + "-" +
                 std::to_string(bundle.segments[si].last) + ") has no optimised frame");
    auto& seg_samples = it->second;
    std::sort(seg_samples.begin(), seg_samples.end(),
              [](const auto& a, const auto& b) { return a.frame_index < b.frame_index; });
    const auto& seg = bundle.segments[si];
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
            double(bundle.frames[f].number - bundle.frames[a.frame_index].number) /
            double(bundle.frames[b.frame_index].number - bundle.frames[a.frame_index].number);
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

void write_poses_json(const std::filesystem::path& file, const std::vector<FramePose>& poses,
                      const MadeFrom& made_from) {
  nlohmann::json frames = nlohmann::json::array();
  for (const FramePose& p : poses)
    frames.push_back(
        {{"frame", p.frame},
         {"segment", p.segment},
         {"optimised", p.optimised},
         {"mask_only", p.mask_only},
         {"T_world_from_object", matrix_json(p.T_world_from_object)},
         {"T_camera_from_object", matrix_json(p.T_camera_from_object)},
         {"T_hand_from_object",
          p.T_hand_from_object ? matrix_json(*p.T_hand_from_object) : nlohmann::json(nullptr)},
         {"scale", p.scale}});
  const nlohmann::json doc = {
      {"copvk_poses", 1.1},
      {"bundle", {{"name", made_from.bundle_name}, {"sha256", made_from.bundle_sha256}}},
      {"frames", frames}};
  io::write_text_file_atomic(file, doc.dump(1) + "\n");
}

}  // namespace copvk::results
