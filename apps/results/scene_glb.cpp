#include "results/scene_glb.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"
#include "io/atomic_file.h"

namespace copvk::results {

using nlohmann::json;

namespace {

constexpr int kFloat = 5126, kUint = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class GlbBuilder {
 public:
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "copvk"}}}};

  // A buffer view over `bytes`, 4-byte aligned; target 0 for none.
  int view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4) bin_.push_back('\0');
    json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    bin_.append(static_cast<const char*>(data), bytes);
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size()) - 1;
  }
  // A float accessor of `width` components per element, with min and max.
  int floats(const std::vector<float>& values, int width, const char* type, int target) {
    const std::size_t count = values.size() / width;
    std::vector<float> lo(width, 3e38f), hi(width, -3e38f);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < width; ++c) {
        lo[c] = std::min(lo[c], values[i * width + c]);
        hi[c] = std::max(hi[c], values[i * width + c]);
      }
    doc["accessors"].push_back({{"bufferView", view(values.data(), values.size() * 4, target)},
                                {"componentType", kFloat},
                                {"count", count},
                                {"type", type},
                                {"min", lo},
                                {"max", hi}});
    return int(doc["accessors"].size()) - 1;
  }
  int indices(const std::vector<std::uint32_t>& values) {
    doc["accessors"].push_back(
        {{"bufferView", view(values.data(), values.size() * 4, kElementArrayBuffer)},
         {"componentType", kUint},
         {"count", values.size()},
         {"type", "SCALAR"}});
    return int(doc["accessors"].size()) - 1;
  }
  int mesh(const std::string& name, int positions, int index_accessor, int material) {
    doc["meshes"].push_back({{"name", name},
                             {"primitives",
                              {{{"attributes", {{"POSITION", positions}}},
                                {"indices", index_accessor},
                                {"material", material},
                                {"mode", 4}}}}});
    return int(doc["meshes"].size()) - 1;
  }

  std::string glb() const {
    json out = doc;
    out["buffers"] = {{{"byteLength", bin_.size()}}};
    std::string text = out.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string bin = bin_;
    while (bin.size() % 4) bin.push_back('\0');
    std::string file;
    const auto u32 = [&](std::uint32_t v) { file.append(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534A);  // "JSON"
    file += text;
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    file += bin;
    return file;
  }

 private:
  std::string bin_;
};

void check_mesh(const SceneMesh& m, const char* what) {
  const std::size_t n = m.vertices.size() / 3;
  if (n == 0 || m.faces.empty() || m.faces.size() % 3)
    fail_input(std::string("scene.glb: the ") + what + " mesh has no triangles");
  for (std::uint32_t i : m.faces)
    if (i >= n)
      fail_input(std::string("scene.glb: the ") + what + " mesh has an index past its vertices");
}

}  // namespace

void write_scene_glb(const std::filesystem::path& file, const SceneMesh& object,
                     const std::vector<std::uint32_t>& hand_faces,
                     const std::vector<SceneFrame>& frames) {
  check_mesh(object, "object");
  if (frames.empty()) fail_input("scene.glb: no frames");
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (!(frames[i].time_s > frames[i - 1].time_s))
      fail_input("scene.glb: frame times must increase strictly");
  GlbBuilder g;
  g.doc["materials"] = {{{"name", "object"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {1.0, 0.85, 0.0, 1.0}}, {"metallicFactor", 0.0}}}},
                        {{"name", "hand"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.1, 0.35, 1.0, 1.0}}, {"metallicFactor", 0.0}}}}};
  const int object_mesh = g.mesh("object", g.floats(object.vertices, 3, "VEC3", kArrayBuffer),
                                 g.indices(object.faces), 0);
  std::vector<float> times, translations, rotations, scales;
  for (const SceneFrame& f : frames) {
    times.push_back(float(f.time_s));
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = f.T_world_from_object[4 * i + j];
    const Eigen::Quaterniond q(r);
    for (double t : {f.T_world_from_object[3], f.T_world_from_object[7], f.T_world_from_object[11]})
      translations.push_back(float(t));
    for (double c : {q.x(), q.y(), q.z(), q.w()}) rotations.push_back(float(c));
    for (int k = 0; k < 3; ++k) scales.push_back(float(f.scale));
  }
  const int time_accessor = g.floats(times, 1, "SCALAR", 0);
  json nodes = json::array(), samplers = json::array(), channels = json::array();
  nodes.push_back({{"name", "object"}, {"mesh", object_mesh}});
  const auto animate = [&](int node, const char* path, const std::vector<float>& values,
                           const char* type, int width, const char* interpolation) {
    samplers.push_back({{"input", time_accessor},
                        {"output", g.floats(values, width, type, 0)},
                        {"interpolation", interpolation}});
    channels.push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  animate(0, "translation", translations, "VEC3", 3, "LINEAR");
  animate(0, "rotation", rotations, "VEC4", 4, "LINEAR");
  animate(0, "scale", scales, "VEC3", 3, "LINEAR");
  int hand_indices = -1;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& v = frames[i].hand_vertices;
    if (v.empty()) continue;
    check_mesh({v, hand_faces}, "hand");
    if (hand_indices < 0) hand_indices = g.indices(hand_faces);
    const int mesh =
        g.mesh("hand_" + std::to_string(i), g.floats(v, 3, "VEC3", kArrayBuffer), hand_indices, 1);
    nodes.push_back({{"name", "hand_" + std::to_string(i)}, {"mesh", mesh}, {"scale", {0, 0, 0}}});
    std::vector<float> visible(frames.size() * 3, 0.0f);
    std::fill_n(visible.begin() + 3 * i, 3, 1.0f);
    animate(int(nodes.size()) - 1, "scale", visible, "VEC3", 3, "STEP");
  }
  json roots = json::array();
  for (std::size_t n = 0; n < nodes.size(); ++n) roots.push_back(n);
  g.doc["nodes"] = nodes;
  g.doc["scenes"] = {{{"name", "copvk reconstruction"}, {"nodes", roots}}};
  g.doc["scene"] = 0;
  g.doc["animations"] = {{{"name", "timeline"}, {"samplers", samplers}, {"channels", channels}}};
  io::write_text_file_atomic(file, g.glb());
}

}  // namespace copvk::results
