#pragma once
// COP's input, in memory: one hand interaction timeline. The object's template mesh, the
// camera per frame, the hands' meshes per frame, the segments, and the frames' masks, which
// the solver asks for one frame at a time through `masks` (so that a caller can read them from
// disk, decode them from video or hold them in memory, and COP itself reads no file).
// hit::Bundle converts a bundle on disk into one (hit/timeline.h).
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace copvk::cop {

using Matrix4 = std::array<double, 16>;  // row-major rigid transform

enum class SegmentType { Static, Unstable, Stable };
const char* segment_type_name(SegmentType type);  // "static", "unstable", "stable"

struct Camera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels, OpenCV convention
};

struct HandTopology {
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::vector<std::uint32_t>> contact_regions;  // fingertips first, then palm areas
  std::uint32_t fingertip_regions = 5;
};

struct HandTrack {
  HandTopology topology;
  std::size_t vertex_count = 0;  // V
  std::vector<float> vertices;   // F x V x 3, camera frame, metres
  // F: nullopt where the hand was not detected.
  std::vector<std::optional<Matrix4>> T_camera_from_hand;
};

struct Frame {
  std::int64_t number = 0;  // source frame number, increasing along the timeline
  std::optional<Matrix4> T_world_from_camera;
  Camera camera;
  bool object_visible = false;  // the object mask has a pixel set
};

struct Segment {
  SegmentType type = SegmentType::Static;
  std::int64_t first = 0, last = 0;             // source frame numbers, inclusive
  std::optional<std::string> hand;              // "left" or "right" for hand segments
  std::size_t first_index = 0, last_index = 0;  // into Timeline::frames
};

// One frame's masks, camera.width x camera.height bytes each, row by row, non-zero where set:
// the object, and whatever may hide it (hands, other objects); `occluder` may be empty.
struct FrameMasks {
  std::vector<std::uint8_t> object, occluder;
};

struct ObjectTemplate {
  std::string category;              // chooses the stable-grasp priors
  std::vector<float> vertices;       // V x 3, object frame, metres
  std::vector<std::uint32_t> faces;  // F x 3
  // Unit, object frame: the direction that points up when the object stands as it usually
  // rests (static segments then start from that face only).
  std::optional<std::array<double, 3>> up;
  // The mesh is the object itself rather than a category's template: ScaleMode::Auto then
  // holds the scale at 1.
  bool is_instance = false;
};

struct Timeline {
  std::string name;  // names the timeline in messages
  ObjectTemplate object;
  std::map<std::string, HandTrack> hands;  // by side, "left" and "right"
  std::vector<Frame> frames;
  std::vector<Segment> segments;  // in frame order; neighbours may share a frame
  // Unit, world frame: against gravity. Absent: +z.
  std::optional<std::array<double, 3>> world_up;
  // Frame i's masks. Called from the thread running COP, once or a few times per frame used.
  std::function<FrameMasks(std::size_t frame_index)> masks;
};

std::array<double, 3> world_up_or_z(const Timeline& timeline);

// Throws copvk::Error (InvalidInput) naming the timeline and the first member that is
// inconsistent (sizes, indices, sides, a segment's frame range, a missing mask source).
void check_timeline(const Timeline& timeline);

// Frame i's masks from Timeline::masks, checked against the frame's camera size. Throws
// copvk::Error (InvalidInput) naming the timeline and frame where they do not fit.
FrameMasks frame_masks(const Timeline& timeline, std::size_t i);

}  // namespace copvk::cop
