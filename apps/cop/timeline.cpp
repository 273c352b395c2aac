#include "copvk/cop/timeline.h"

#include <cmath>

#include "copvk/engine/error.h"

namespace copvk::cop {
namespace {

[[noreturn]] void fail(const Timeline& t, const std::string& what) {
  fail_input((t.name.empty() ? std::string("timeline") : "timeline " + t.name) + ": " + what);
}

bool unit(const std::array<double, 3>& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return std::isfinite(n) && std::abs(n - 1) < 1e-3;
}

void check_hand(const Timeline& t, const std::string& side, const HandTrack& h) {
  const std::string at = "hands." + side;
  if (side != "left" && side != "right") fail(t, at + ": expected the side left or right");
  if (h.vertex_count == 0) fail(t, at + ".vertex_count: expected at least one vertex");
  if (h.vertices.size() != t.frames.size() * h.vertex_count * 3)
    fail(t, at + ".vertices: expected frames x vertex_count x 3 = " +
                std::to_string(t.frames.size() * h.vertex_count * 3) + " floats, got " +
                std::to_string(h.vertices.size()));
  if (h.T_camera_from_hand.size() != t.frames.size())
    fail(t, at + ".T_camera_from_hand: expected one entry per frame (" +
                std::to_string(t.frames.size()) + "), got " +
                std::to_string(h.T_camera_from_hand.size()));
  for (const auto& f : h.topology.faces)
    for (std::uint32_t v : f)
      if (v >= h.vertex_count) fail(t, at + ".topology.faces: vertex index out of range");
  const auto& regions = h.topology.contact_regions;
  if (h.topology.fingertip_regions == 0 || h.topology.fingertip_regions >= regions.size())
    fail(t, at + ".topology: expected fingertip regions followed by at least one palm region");
  for (const auto& r : regions) {
    if (r.empty()) fail(t, at + ".topology.contact_regions: a region is empty");
    for (std::uint32_t v : r)
      if (v >= h.vertex_count) fail(t, at + ".topology.contact_regions: vertex index out of range");
  }
}

}  // namespace

const char* segment_type_name(SegmentType type) {
  switch (type) {
    case SegmentType::Static:
      return "static";
    case SegmentType::Unstable:
      return "unstable";
    case SegmentType::Stable:
      return "stable";
  }
  return "?";
}

std::array<double, 3> world_up_or_z(const Timeline& timeline) {
  return timeline.world_up.value_or(std::array<double, 3>{0, 0, 1});
}

void check_timeline(const Timeline& t) {
  const ObjectTemplate& o = t.object;
  if (o.vertices.empty() || o.vertices.size() % 3 != 0)
    fail(t, "object.vertices: expected V x 3 floats, V > 0");
  if (o.faces.empty() || o.faces.size() % 3 != 0)
    fail(t, "object.faces: expected F x 3 indices, F > 0");
  for (std::uint32_t v : o.faces)
    if (v >= o.vertices.size() / 3) fail(t, "object.faces: vertex index out of range");
  for (float x : o.vertices)
    if (!std::isfinite(x)) fail(t, "object.vertices: expected finite coordinates");
  if (o.up && !unit(*o.up)) fail(t, "object.up: expected a unit vector");
  if (t.world_up && !unit(*t.world_up)) fail(t, "world_up: expected a unit vector");
  if (!t.masks) fail(t, "masks: expected a function giving each frame's masks");
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    const Camera& c = t.frames[i].camera;
    if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0))
      fail(t,
           "frames[" + std::to_string(i) + "].camera: expected a positive size and focal length");
    if (i > 0 && t.frames[i].number <= t.frames[i - 1].number)
      fail(t, "frames[" + std::to_string(i) + "].number: expected increasing frame numbers");
  }
  for (const auto& [side, hand] : t.hands) check_hand(t, side, hand);
  if (t.segments.empty()) fail(t, "segments: expected at least one");
  for (std::size_t s = 0; s < t.segments.size(); ++s) {
    const Segment& seg = t.segments[s];
    const std::string at = "segments[" + std::to_string(s) + "]";
    if (seg.first_index > seg.last_index || seg.last_index >= t.frames.size())
      fail(t, at + ": expected first_index <= last_index < the number of frames");
    if (s > 0 && seg.first_index < t.segments[s - 1].last_index)
      fail(t, at + ": expected to start where the segment before it ends, or later");
    const bool hand = seg.type != SegmentType::Static;
    if (hand != seg.hand.has_value())
      fail(t, at + ".hand: expected a hand for unstable and stable segments only");
    if (seg.hand && !t.hands.count(*seg.hand))
      fail(t, at + ".hand: no hand " + *seg.hand + " in hands");
    if (seg.first != t.frames[seg.first_index].number ||
        seg.last != t.frames[seg.last_index].number)
      fail(t,
           at + ": expected first and last to be the numbers of frames first_index and last_index");
    if (seg.type == SegmentType::Static)
      for (std::size_t i = seg.first_index; i <= seg.last_index; ++i)
        if (!t.frames[i].T_world_from_camera)
          fail(t, "frames[" + std::to_string(i) +
                      "].T_world_from_camera: expected a camera pose in every frame of a static "
                      "segment");
  }
}

FrameMasks frame_masks(const Timeline& t, std::size_t i) {
  FrameMasks m = t.masks(i);
  const Camera& c = t.frames.at(i).camera;
  const std::size_t pixels = std::size_t(c.width) * std::size_t(c.height);
  const std::string at = "frame " + std::to_string(t.frames[i].number) + " masks: expected ";
  if (m.object.size() != pixels)
    fail(t, at + "an object mask of " + std::to_string(c.width) + " x " + std::to_string(c.height) +
                " bytes, got " + std::to_string(m.object.size()));
  if (!m.occluder.empty() && m.occluder.size() != pixels)
    fail(t, at + "no occluder mask or one of " + std::to_string(pixels) + " bytes, got " +
                std::to_string(m.occluder.size()));
  return m;
}

}  // namespace copvk::cop
