#pragma once
// A HIT bundle (docs/format.md, version 1), loaded and validated: the object, the camera, the
// hands' meshes per frame, the frames with their masks and camera poses, the timeline.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "copvk/cop/timeline.h"

namespace copvk::hit {

// The timeline's types, which COP's in-memory input (cop/timeline.h) shares.
using cop::Camera;
using cop::HandTopology;
using cop::HandTrack;
using cop::Matrix4;
using cop::Segment;
using cop::segment_type_name;
using cop::SegmentType;

// BOP models_info.json symmetries, in the mesh's own units.
struct Symmetry {
  std::vector<Matrix4> discrete;
  struct Continuous {
    std::array<double, 3> axis{}, offset{};
  };
  std::vector<Continuous> continuous;
};

struct ObjectInfo {
  std::filesystem::path mesh;
  std::string category;
  std::string units;               // m, cm or mm
  double metres_per_unit = 1;      // 1, 0.01 or 0.001
  std::optional<double> diameter;  // mesh units, as BOP's models_info.json gives it
  Symmetry symmetry;
  // Unit, mesh frame: the direction that points up when the object stands as it usually rests.
  std::optional<std::array<double, 3>> up;
};

struct Frame {
  std::int64_t number = 0;  // source frame number
  std::optional<std::filesystem::path> image;
  std::filesystem::path object_mask;
  std::vector<std::filesystem::path> occluder_masks;
  std::optional<Matrix4> T_world_from_camera;
  Camera camera;                // the bundle's, or this frame's override
  bool object_visible = false;  // the object mask has a non-zero pixel
};

// The exact hand of one side, where the bundle has it (generated data, datasets with 3D hands).
struct GroundTruthHand {
  std::size_t vertex_count = 0;
  std::vector<float> vertices;  // F x V x 3, camera frame, metres
  // F lists of hand vertices in contact with the object (the 1 cm rule of docs/method.md,
  // "Metrics"), or empty.
  std::vector<std::vector<std::uint32_t>> contacts;
};

struct GroundTruth {
  std::vector<std::optional<Matrix4>> T_world_from_object;  // F, or empty; nullopt = unknown
  std::vector<std::optional<Matrix4>> T_world_from_camera;  // F, or empty
  std::optional<std::filesystem::path> object_mesh;
  std::map<std::string, GroundTruthHand> hands;  // by side
};

struct Bundle {
  std::filesystem::path directory;  // paths below are resolved against it
  std::string name;
  ObjectInfo object;
  Camera camera;
  std::map<std::string, HandTrack> hands;  // by side
  std::vector<Frame> frames;
  std::vector<Segment> segments;
  std::optional<GroundTruth> ground_truth;
  // Unit, world frame: against gravity. Absent: not declared (copvk then assumes +z).
  std::optional<std::array<double, 3>> world_up;
  std::vector<std::string> warnings;
  std::filesystem::path json_file;           // the hit.json read
  std::vector<std::filesystem::path> files;  // every file it names, in the order read
};

// The bundle's world up, or +z where it declares none.
std::array<double, 3> world_up_or_z(const Bundle& bundle);

struct LoadOptions {
  // Every file a bundle names must resolve, after symlinks, inside the bundle's folder unless
  // this is set (docs/format.md, "Untrusted input").
  bool allow_outside_paths = false;
  // Called before each frame and each file is read; it may throw to stop a long load (the
  // command line's Ctrl-C and SIGTERM), and the exception passes through load_bundle.
  std::function<void()> poll;
};

// Reads DIR/hit.json (or the given .json file) and everything it names, checking all of it.
// Throws copvk::Error (InvalidInput) listing every problem found, each naming the file, the
// JSON path and what was expected.
Bundle load_bundle(const std::filesystem::path& path, const LoadOptions& options = {});

// SHA-256 over hit.json and every file it names, each with its name relative to the bundle:
// what a run's poses.json records, so that `eval` knows the poses were made from this bundle.
// Reads the files again, calling `poll` before each; throws copvk::Error (InvalidInput) naming one
// that cannot be read.
std::string bundle_sha256(const Bundle& bundle, const std::function<void()>& poll = {});

}  // namespace copvk::hit
