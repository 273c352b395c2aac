#pragma once
// HOT3D recording files besides the hands (umetrack_io.h): pose tables (headset_trajectory.csv,
// dynamic_objects.csv: object_uid, timestamp[ns], t_wo_xyz [m], q_wo_wxyz) and Quest 3 camera
// models (camera_models.json: per camera its label, image size, projection parameters — f, f,
// cx, cy, then distortion — and T_Device_Camera).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace copvk::io {

// Row-major 4x4 from a translation and a (w, x, y, z) quaternion, normalised. Returns false for
// a quaternion whose norm is not between 0.5 and 2.
bool rigid_from_translation_quaternion(const double* t, const double* q_wxyz,
                                       std::array<double, 16>& T);

struct Hot3dPose {
  std::string uid;
  std::int64_t timestamp_ns = 0;
  std::array<double, 16> T_world_from_local{};  // row-major
};

std::vector<Hot3dPose> load_hot3d_pose_csv(const std::filesystem::path& path);

struct Hot3dCamera {
  std::string label, projection;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // the model's pinhole part, pixels
  std::array<double, 16> T_device_from_camera{};
};

std::vector<Hot3dCamera> load_hot3d_camera_models(const std::filesystem::path& path);

}  // namespace copvk::io
