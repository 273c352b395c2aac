#pragma once
// poses.json (docs/format.md, "Outputs"): the object's pose in every frame of the timeline
// (cop/frame_poses.h).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "copvk/cop/frame_poses.h"

namespace copvk::results {

// The bundle poses were made from: its name and hit::bundle_sha256.
struct MadeFrom {
  std::string bundle_name, bundle_sha256;
};

// {"copvk_poses": 1.1, "bundle": {"name", "sha256"}, "frames": [{"frame", "segment",
// "optimised", "mask_only", "T_world_from_object", "T_camera_from_object",
// "T_hand_from_object" (or null), "scale"}]}, written atomically.
void write_poses_json(const std::filesystem::path& file, const std::vector<cop::FramePose>& poses,
                      const MadeFrom& made_from);

}  // namespace copvk::results
