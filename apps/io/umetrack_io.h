#pragma once
// UmeTrack / HOT3D hand files: the hand model (generic_hand_model.json, or a HOT3D
// umetrack_hand_user_profile.json holding it under "hand_model"; millimetres, converted to
// metres) and the pose trajectory (umetrack_hand_pose_trajectory.jsonl: per line a timestamp
// and per hand, "0" left and "1" right, wrist_xform {t_xyz in metres, q_wxyz} and 22 joint
// angles of which UmeTrack uses 20).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "copvk/optim/hands/umetrack_hand.h"

namespace copvk::io {

UmeTrackModel load_umetrack_model(const std::filesystem::path& path);

struct UmeTrackHandPose {
  std::array<double, 16> T_world_from_wrist{};  // row-major
  std::vector<double> joint_angles;
  double confidence = 0;
};

struct UmeTrackFrame {
  std::int64_t timestamp_ns = 0;
  std::map<bool, UmeTrackHandPose> hands;  // by right_hand
};

std::vector<UmeTrackFrame> load_umetrack_trajectory(const std::filesystem::path& path);

}  // namespace copvk::io
