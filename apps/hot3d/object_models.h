#pragma once
// HOT3D's object meshes as ../shared/data/objects/hot3d holds them: NAME.obj (metres, in the
// frame HOT3D's object poses use) and models_info.json (BOP style, per model its name,
// original_id — the HOT3D object uid —, diameter and symmetries).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace copvk::hot3d {

struct ObjectModel {
  std::string uid, name;
  std::filesystem::path mesh;  // DIR/NAME.obj
  nlohmann::json symmetry;     // {"symmetries_discrete": ..., "symmetries_continuous": ...}, or {}
  std::optional<double> diameter;  // metres
};

// The models of DIR/models_info.json whose mesh DIR/NAME.obj exists. Throws copvk::Error
// (InvalidInput) naming the file when models_info.json is missing or malformed.
std::vector<ObjectModel> load_object_models(const std::filesystem::path& directory);

}  // namespace copvk::hot3d
