#include "results/poses_file.h"

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace copvk::results {

namespace {

nlohmann::json matrix_json(const cop::Matrix4& m) {
  return std::vector<double>(m.begin(), m.end());
}

}  // namespace

void write_poses_json(const std::filesystem::path& file, const std::vector<cop::FramePose>& poses,
                      const MadeFrom& made_from) {
  nlohmann::json frames = nlohmann::json::array();
  for (const cop::FramePose& p : poses)
    frames.push_back(
        {{"frame", p.frame},
         {"segment", p.segment},
         {"optimised", p.optimised},
         {"mask_only", p.mask_only},
         {"T_world_from_object", matrix_json(p.T_world_from_object)},
         {"T_camera_from_object", matrix_json(p.T_camera_from_object)},
         {"T_hand_from_object",
          p.T_hand_from_object ? matrix_json(*p.T_hand_from_object) : nlohmann::json(nullptr)},
         {"scale", p.scale}});
  const nlohmann::json doc = {
      {"copvk_poses", 1.1},
      {"bundle", {{"name", made_from.bundle_name}, {"sha256", made_from.bundle_sha256}}},
      {"frames", frames}};
  io::write_text_file_atomic(file, doc.dump(1) + "\n");
}

}  // namespace copvk::results
