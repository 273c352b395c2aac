#pragma once
// What happens in a generated timeline, frame by frame and noise-free: where the object, the
// hands and the camera are. The physical story of each segment type (docs/synthetic.md):
// static, the object rests and the hands idle; unstable, a hand reaches, closes finger by
// finger and the object starts to move while the grip forms (or the reverse when it is set
// down); stable, the object travels with the hand while the fingers keep moving a little, its
// pose in the hand refitted each frame (Kabsch) so the same object points stay under the same
// fingertips.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "io/triangle_mesh.h"
#include "synth/hand_rig.h"
#include "synth/poses.h"
#include "synth/random.h"
#include "synth/timeline_plan.h"

namespace copvk::synth {

struct HandState {
  Pose T_world_from_hand = Pose::Identity();
  std::vector<double> theta;
};

struct FrameTruth {
  Pose T_world_from_camera = Pose::Identity();
  Pose T_world_from_object = Pose::Identity();
  std::array<HandState, 2> hands;  // [left, right]
};

struct Story {
  std::vector<FrameTruth> frames;
  std::vector<PlannedSegment> segments;  // every hand segment's hand resolved
};

// `object`: the ground-truth mesh (metres, z up in its own frame). `rigs`: [left, right].
// `fingers_off`: the chance that each of the middle, ring and pinky fingers stays off the object
// in a grasp.
Story make_story(const io::TriangleMesh& object, std::vector<PlannedSegment> segments,
                 const std::array<HandRig, 2>& rigs, HandSide main_side, double fingers_off,
                 Random& random);

inline int side_index(HandSide s) { return s == HandSide::Left ? 0 : 1; }
inline const char* side_name(HandSide s) { return s == HandSide::Left ? "left" : "right"; }

}  // namespace copvk::synth
