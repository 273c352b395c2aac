#include "hot3d/object_models.h"

#include <fstream>

#include "io/errors.h"

namespace copvk::hot3d {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<ObjectModel> load_object_models(const fs::path& dir) {
  const fs::path file = dir / "models_info.json";
  std::ifstream in(file);
  if (!in)
    io::fail_file(file,
                  "cannot open; expected HOT3D's models_info.json next to its NAME.obj meshes");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const std::exception& e) {
    io::fail_file(file, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) io::fail_file(file, "expected an object of models by id");
  std::vector<ObjectModel> models;
  for (const auto& [id, info] : doc.items()) {
    if (!info.is_object() || !info.contains("name") || !info["name"].is_string() ||
        !info.contains("original_id") || !info["original_id"].is_string())
      io::fail_file(file, id + ": expected \"name\" and \"original_id\" strings");
    ObjectModel m;
    m.name = info["name"];
    m.uid = info["original_id"];
    m.mesh = dir / (m.name + ".obj");
    m.symmetry = json::object();
    for (const char* key : {"symmetries_discrete", "symmetries_continuous"})
      if (info.contains(key)) m.symmetry[key] = info[key];
    if (info.contains("diameter")) {
      if (!info["diameter"].is_number() || !(info["diameter"].get<double>() > 0))
        io::fail_file(file, id + ".diameter: expected a diameter > 0 in metres");
      m.diameter = info["diameter"].get<double>();
    }
    if (fs::is_regular_file(m.mesh)) models.push_back(std::move(m));
  }
  return models;
}

}  // namespace copvk::hot3d
