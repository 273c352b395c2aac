#pragma once
// A HOT3D Quest 3 recording as the test sample holds it (../shared/data/hot3d_sample/Quest3/*):
// headset and object poses, camera models, UmeTrack hands, all on one timeline. Frame t is the
// t-th timestamp of headset_trajectory.csv; every other table must have an entry at exactly
// that timestamp.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "copvk/optim/hands/umetrack_hand.h"
#include "io/hot3d_io.h"
#include "io/umetrack_io.h"

namespace copvk::hot3d {

using Matrix4 = std::array<double, 16>;  // row-major

struct Hot3dSample {
  std::filesystem::path directory;
  std::vector<std::int64_t> timestamps_ns;              // F, increasing
  std::vector<Matrix4> T_world_from_headset;            // F
  std::map<std::string, std::vector<Matrix4>> objects;  // by uid: F poses T_world_from_object
  std::vector<io::UmeTrackFrame> hands;                 // F
  UmeTrackModel hand_model;
  std::vector<io::Hot3dCamera> cameras;
};

// Reads DIR's headset_trajectory.csv, dynamic_objects.csv, camera_models.json,
// umetrack_hand_pose_trajectory.jsonl and umetrack_hand_user_profile.json. Throws copvk::Error
// (InvalidInput) naming the missing or inconsistent file and what was expected.
Hot3dSample load_hot3d_sample(const std::filesystem::path& directory);

}  // namespace copvk::hot3d
