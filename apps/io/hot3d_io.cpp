#include "io/hot3d_io.h"
#include "io/input_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/errors.h"

namespace copvk::io {

namespace fs = std::filesystem;

bool rigid_from_translation_quaternion(const double* t, const double* q,
                                       std::array<double, 16>& T) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0.5 && norm < 2)) return false;
  const double w = q[0] / norm, x = q[1] / norm, y = q[2] / norm, z = q[3] / norm;
  T = {1 - 2 * (y * y + z * z),
       2 * (x * y - w * z),
       2 * (x * z + w * y),
       t[0],
       2 * (x * y + w * z),
       1 - 2 * (x * x + z * z),
       2 * (y * z - w * x),
       t[1],
       2 * (x * z - w * y),
       2 * (y * z + w * x),
       1 - 2 * (x * x + y * y),
       t[2],
       0,
       0,
       0,
       1};
  return true;
}

std::vector<Hot3dPose> load_hot3d_pose_csv(const fs::path& path) {
  if (std::error_code ec; fs::exists(path, ec)) require_regular_file(path, "HOT3D pose file");
  std::ifstream in(path);
  if (!in) fail_file(path, "cannot open the HOT3D pose table");
  std::string line;
  std::getline(in, line);
  if (line.rfind("object_uid,timestamp[ns],t_wo_x[m]", 0) != 0)
    fail_line(
        path, 1,
        "expected the header object_uid,timestamp[ns],t_wo_x[m],t_wo_y[m],t_wo_z[m],q_wo_w,...");
  std::vector<Hot3dPose> poses;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream fields(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (cells.size() != 9) fail_line(path, n, "expected 9 comma-separated values");
    Hot3dPose p;
    p.uid = cells[0];
    double v[7];
    try {
      p.timestamp_ns = std::stoll(cells[1]);
      for (int i = 0; i < 7; ++i) v[i] = std::stod(cells[2 + i]);
    } catch (const std::exception&) {
      fail_line(path, n, "expected a timestamp and 7 numbers after the uid");
    }
    if (!rigid_from_translation_quaternion(v, v + 3, p.T_world_from_local))
      fail_line(path, n, "q_wo_wxyz is not a rotation quaternion");
    poses.push_back(p);
  }
  return poses;
}

std::vector<Hot3dCamera> load_hot3d_camera_models(const fs::path& path) {
  if (std::error_code ec; fs::exists(path, ec)) require_regular_file(path, "HOT3D camera file");
  std::ifstream in(path);
  if (!in) fail_file(path, "cannot open the HOT3D camera models");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    fail_file(path, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_array()) fail_file(path, "expected a list of camera models");
  std::vector<Hot3dCamera> cameras;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    std::string where = "[";
    where += std::to_string(i);
    where += "]: ";
    try {
      const auto& c = doc[i];
      Hot3dCamera cam;
      cam.label = c.at("label").get<std::string>();
      cam.projection = c.at("projectionModelType").get<std::string>();
      cam.width = c.at("imageWidth").get<int>();
      cam.height = c.at("imageHeight").get<int>();
      const auto params = c.at("projectionParams").get<std::vector<double>>();
      if (params.size() < 4)
        fail_file(path, where + "projectionParams: expected at least f, f, cx, cy");
      cam.fx = params[0], cam.fy = params[1], cam.cx = params[2], cam.cy = params[3];
      const auto t = c.at("T_Device_Camera").at("translation_xyz").get<std::vector<double>>();
      const auto q = c.at("T_Device_Camera").at("quaternion_wxyz").get<std::vector<double>>();
      if (t.size() != 3 || q.size() != 4 ||
          !rigid_from_translation_quaternion(t.data(), q.data(), cam.T_device_from_camera))
        fail_file(path,
                  where + "T_Device_Camera: expected translation_xyz[3] and a quaternion_wxyz[4]");
      cameras.push_back(cam);
    } catch (const nlohmann::json::exception& e) {
      fail_file(path, where +
                          std::string("expected label, projectionModelType, imageWidth, "
                                      "imageHeight, projectionParams, T_Device_Camera: ") +
                          e.what());
    }
  }
  return cameras;
}

}  // namespace copvk::io
