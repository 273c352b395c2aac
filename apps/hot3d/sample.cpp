#include "hot3d/sample.h"

#include <algorithm>

#include "io/errors.h"

namespace copvk::hot3d {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFiles[] = {"headset_trajectory.csv", "dynamic_objects.csv",
                                  "camera_models.json", "umetrack_hand_pose_trajectory.jsonl",
                                  "umetrack_hand_user_profile.json"};

std::size_t frame_at(const std::vector<std::int64_t>& timestamps, std::int64_t t,
                     const fs::path& file) {
  const auto it = std::lower_bound(timestamps.begin(), timestamps.end(), t);
  if (it == timestamps.end() || *it != t)
    io::fail_file(file, "timestamp " + std::to_string(t) +
                            " ns: expected one of headset_trajectory.csv's timestamps");
  return std::size_t(it - timestamps.begin());
}

}  // namespace

Hot3dSample load_hot3d_sample(const fs::path& dir) {
  if (!fs::is_directory(dir))
    fail_input(dir.string() + ": expected a HOT3D Quest 3 recording directory");
  for (const char* name : kFiles)
    if (!fs::is_regular_file(dir / name))
      io::fail_file(dir / name,
                    "missing; a HOT3D Quest 3 recording directory holds headset_trajectory.csv, "
                    "dynamic_objects.csv, camera_models.json, umetrack_hand_pose_trajectory.jsonl "
                    "and umetrack_hand_user_profile.json");
  Hot3dSample s;
  s.directory = dir.lexically_normal();
  if (!s.directory.has_filename()) s.directory = s.directory.parent_path();  // "DIR/"
  const fs::path headset_file = dir / "headset_trajectory.csv";
  for (const io::Hot3dPose& p : io::load_hot3d_pose_csv(headset_file)) {
    if (!s.timestamps_ns.empty() && p.timestamp_ns <= s.timestamps_ns.back())
      io::fail_file(headset_file, "expected strictly increasing timestamps; " +
                                      std::to_string(p.timestamp_ns) + " follows " +
                                      std::to_string(s.timestamps_ns.back()));
    s.timestamps_ns.push_back(p.timestamp_ns);
    s.T_world_from_headset.push_back(p.T_world_from_local);
  }
  if (s.timestamps_ns.empty()) io::fail_file(headset_file, "expected at least one headset pose");
  const std::size_t F = s.timestamps_ns.size();

  const fs::path objects_file = dir / "dynamic_objects.csv";
  std::map<std::string, std::vector<bool>> seen;
  for (const io::Hot3dPose& p : io::load_hot3d_pose_csv(objects_file)) {
    const std::size_t t = frame_at(s.timestamps_ns, p.timestamp_ns, objects_file);
    auto& poses = s.objects[p.uid];
    auto& have = seen[p.uid];
    poses.resize(F);
    have.resize(F);
    poses[t] = p.T_world_from_local;
    have[t] = true;
  }
  for (const auto& [uid, have] : seen)
    if (std::count(have.begin(), have.end(), true) != std::ptrdiff_t(F))
      io::fail_file(objects_file, "object " + uid + ": expected a pose at each of the " +
                                      std::to_string(F) + " headset timestamps");
  if (s.objects.empty()) io::fail_file(objects_file, "expected at least one object pose");

  const fs::path hands_file = dir / "umetrack_hand_pose_trajectory.jsonl";
  s.hands.resize(F);
  std::vector<bool> have_hands(F);
  for (io::UmeTrackFrame& h : io::load_umetrack_trajectory(hands_file)) {
    const std::size_t t = frame_at(s.timestamps_ns, h.timestamp_ns, hands_file);
    have_hands[t] = true;
    s.hands[t] = std::move(h);
  }
  for (std::size_t t = 0; t < F; ++t)
    if (!have_hands[t])
      io::fail_file(hands_file, "expected a line for headset timestamp " +
                                    std::to_string(s.timestamps_ns[t]) + " ns");
  s.hand_model = io::load_umetrack_model(dir / "umetrack_hand_user_profile.json");
  s.cameras = io::load_hot3d_camera_models(dir / "camera_models.json");
  if (s.cameras.empty()) io::fail_file(dir / "camera_models.json", "expected a camera model");
  return s;
}

}  // namespace copvk::hot3d
