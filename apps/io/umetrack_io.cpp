#include "io/umetrack_io.h"
#include "io/input_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/errors.h"
#include "io/hot3d_io.h"

namespace copvk::io {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// `key` of `model` as rows of `width` numbers.
std::vector<std::vector<double>> rows(const fs::path& path, const json& model,
                                      const std::string& key, std::size_t width) {
  const auto it = model.find(key);
  if (it == model.end() || !it->is_array())
    fail_file(path, "hand model: '" + key + "' is missing or not a list");
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& row = (*it)[i];
    if (!row.is_array() || row.size() != width)
      fail_file(path, "hand model: " + key + "[" + std::to_string(i) + "] is not " +
                          std::to_string(width) + " numbers");
    std::vector<double> r;
    for (const json& x : row) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail_file(path, "hand model: " + key + "[" + std::to_string(i) + "] holds a non-number");
      r.push_back(x.get<double>());
    }
    out.push_back(std::move(r));
  }
  return out;
}

json parse(const fs::path& path, std::istream& in) {
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    fail_file(path, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

UmeTrackModel load_umetrack_model(const fs::path& path) {
  if (std::error_code ec; fs::exists(path, ec)) require_regular_file(path, "UmeTrack hand model");
  std::ifstream in(path);
  if (!in) fail_file(path, "cannot open the UmeTrack hand model");
  json doc = parse(path, in);
  if (doc.is_object() && doc.contains("hand_model")) doc = doc["hand_model"];
  if (!doc.is_object()) fail_file(path, "expected a UmeTrack hand model object");
  constexpr double kMetresPerMm = 1e-3;
  UmeTrackModel m;
  for (const auto& r : rows(path, doc, "joint_rotation_axes", 3))
    m.joint_rotation_axes.push_back({r[0], r[1], r[2]});
  for (const auto& r : rows(path, doc, "joint_rest_positions", 3))
    m.joint_rest_positions.push_back(
        {r[0] * kMetresPerMm, r[1] * kMetresPerMm, r[2] * kMetresPerMm});
  if (doc.contains("joint_limits"))
    for (const auto& r : rows(path, doc, "joint_limits", 2)) {
      if (r[0] > r[1])
        fail_file(path, "hand model: a joint limit's lower bound exceeds its upper bound");
      m.joint_limits.push_back({r[0], r[1]});
    }
  if (m.joint_rotation_axes.size() < std::size_t(UmeTrackModel::kAngles) ||
      m.joint_rest_positions.size() != m.joint_rotation_axes.size())
    fail_file(path,
              "hand model: expected at least 20 joints with an axis and a rest position each");
  if (!m.joint_limits.empty() && m.joint_limits.size() != m.joint_rotation_axes.size())
    fail_file(path, "hand model: " + std::to_string(m.joint_limits.size()) + " joint limits for " +
                        std::to_string(m.joint_rotation_axes.size()) + " joints");
  for (const auto& r : rows(path, doc, "mesh_vertices", 3))
    for (double x : r) m.mesh_vertices.push_back(x * kMetresPerMm);
  const std::size_t V = m.vertex_count();
  for (const auto& r : rows(path, doc, "mesh_triangles", 3))
    for (double x : r) {
      if (x < 0 || x >= double(V) || x != std::floor(x))
        fail_file(path, "hand model: a mesh triangle uses vertex " + std::to_string(x) +
                            "; the mesh has " + std::to_string(V));
      m.mesh_triangles.push_back(static_cast<std::uint32_t>(x));
    }
  const auto weights = rows(path, doc, "dense_bone_weights", UmeTrackModel::kFrames);
  if (weights.size() != V)
    fail_file(path, "hand model: " + std::to_string(weights.size()) +
                        " rows of dense_bone_weights for " + std::to_string(V) + " vertices");
  for (const auto& r : weights)
    m.dense_bone_weights.insert(m.dense_bone_weights.end(), r.begin(), r.end());
  if (V == 0 || m.mesh_triangles.empty()) fail_file(path, "hand model: the mesh is empty");
  return m;
}

std::vector<UmeTrackFrame> load_umetrack_trajectory(const fs::path& path) {
  if (std::error_code ec; fs::exists(path, ec)) require_regular_file(path, "UmeTrack trajectory");
  std::ifstream in(path);
  if (!in) fail_file(path, "cannot open the UmeTrack hand pose trajectory");
  std::vector<UmeTrackFrame> frames;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json d;
    try {
      d = json::parse(line);
      UmeTrackFrame f;
      f.timestamp_ns = d.at("timestamp_ns").get<std::int64_t>();
      for (const auto& [side, h] : d.at("hand_poses").items()) {
        if (side != "0" && side != "1")
          fail_line(path, n, "hand '" + side + "'; expected \"0\" (left) or \"1\" (right)");
        UmeTrackHandPose p;
        const auto t = h.at("wrist_xform").at("t_xyz").get<std::vector<double>>();
        const auto q = h.at("wrist_xform").at("q_wxyz").get<std::vector<double>>();
        if (t.size() != 3 || q.size() != 4)
          fail_line(path, n, "wrist_xform needs t_xyz[3] and q_wxyz[4]");
        if (!rigid_from_translation_quaternion(t.data(), q.data(), p.T_world_from_wrist))
          fail_line(path, n, "wrist_xform.q_wxyz is not a rotation");
        p.joint_angles = h.at("joint_angles").get<std::vector<double>>();
        if (p.joint_angles.size() < std::size_t(UmeTrackModel::kAngles))
          fail_line(path, n,
                    std::to_string(p.joint_angles.size()) + " joint angles; expected 20 or more");
        p.confidence = h.value("hand_confidence", 1.0);
        f.hands[side == "1"] = std::move(p);
      }
      frames.push_back(std::move(f));
    } catch (const json::exception& e) {
      fail_line(path, n, std::string("not a UmeTrack pose line: ") + e.what());
    }
  }
  return frames;
}

}  // namespace copvk::io
