#pragma once
// `copvk synth`: a complete HIT bundle (docs/format.md) of a generated hand interaction
// timeline with exact ground truth (docs/synthetic.md).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "copvk/engine/context.h"
#include "copvk/optim/hands/copvk_hand.h"
#include "synth/hand_rig.h"
#include "synth/noise.h"

namespace copvk::synth {

struct SynthOptions {
  std::filesystem::path output;
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> object_mesh;  // else the generated object of `category`
  std::string mesh_units = "m";                      // of object_mesh
  // The axis of object_mesh that points up when it stands (HOT3D's meshes: y); the bundle
  // keeps the mesh in its own frame.
  Eigen::Vector3d mesh_up = Eigen::Vector3d::UnitZ();
  std::string category = "mug";
  std::optional<std::string> timeline;                 // parse_timeline_spec's syntax
  std::optional<std::filesystem::path> timeline_from;  // a published timeline file to sample
  NoiseLevel noise = NoiseLevel::Default;
  bool instance_mismatch = false;
  int frames = 150;
  std::string camera = "epic";
  double image_scale = 1;        // render at this fraction of the camera's resolution, (0, 1]
  std::optional<HandSide> hand;  // the hand of grasps a timeline does not assign
  // The hand model: copvk's own, UmeTrack's (HOT3D's) or the WebXR generic hand.
  HandModel hand_model;
  // The chance that each of the middle, ring and pinky fingers stays off the object in a grasp,
  // held short of touching it.
  double fingers_off = 0;
  // The mesh written in a uniformly random frame (the truth turned with it) instead of z up.
  bool random_object_frame = false;
  // The world turned by a uniformly random rotation (cameras and truth with it; world.up says
  // where up went) instead of z up.
  bool random_world_up = false;
};

struct SynthSummary {
  std::size_t frames = 0, segments = 0;
  std::string timeline;  // "static 0-26, unstable 26-56, ..."
  std::string sampled_from;
};

// Writes the bundle into options.output, which must not exist or be an empty directory; it
// appears complete or not at all. `step` is called before each frame (progress, interruption:
// it may throw to stop, and the partial output is removed).
SynthSummary generate_bundle(const Context& context, const SynthOptions& options,
                             const std::function<void(std::size_t, std::size_t)>& step);

}  // namespace copvk::synth
