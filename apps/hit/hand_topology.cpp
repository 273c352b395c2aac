#include "hit/hand_topology.h"

#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"
#include "hit/json_fields.h"
#include "io/atomic_file.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

using nlohmann::json;

namespace {

std::optional<std::uint32_t> index_at(const json& v, const std::string& path, JsonFields& f) {
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 0xffffffffll) {
    f.problem(path, "expected a vertex index (an integer >= 0), got " + describe(v));
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(v.get<long long>());
}

}  // namespace

std::optional<HandTopology> read_hand_topology(const std::filesystem::path& file,
                                               const std::filesystem::path& shown_as,
                                               Problems& problems) {
  JsonFields f(problems, shown_as);
  json doc;
  try {
    doc = read_json_file(file, "hand topology file");
  } catch (const Error& e) {
    problems.add(e.what());
    return std::nullopt;
  }
  if (!doc.is_object()) {
    f.problem("", "expected a JSON object, got " + describe(doc));
    return std::nullopt;
  }
  const std::size_t before = problems.size();
  HandTopology t;
  if (const json* faces = f.member(doc, "faces", "", true)) {
    if (!faces->is_array() || faces->empty())
      f.problem("faces", "expected a non-empty array of [i, j, k], got " + describe(*faces));
    else if (faces->size() > io::kMaxMeshFaces)
      f.problem("faces", "has " + std::to_string(faces->size()) + " triangles; at most " +
                             std::to_string(io::kMaxMeshFaces) + " are read");
    else
      for (std::size_t i = 0; i < faces->size(); ++i) {
        const std::string path = "faces[" + std::to_string(i) + "]";
        const json& face = (*faces)[i];
        if (!face.is_array() || face.size() != 3) {
          f.problem(path, "expected 3 vertex indices, got " + describe(face));
          continue;
        }
        std::array<std::uint32_t, 3> tri{};
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
          const auto idx = index_at(face[c], path + "[" + std::to_string(c) + "]", f);
          ok = ok && idx.has_value();
          if (idx) tri[c] = *idx;
        }
        if (ok) t.faces.push_back(tri);
      }
  }
  if (const json* regions = f.member(doc, "contact_regions", "", true)) {
    if (!regions->is_array() || regions->empty())
      f.problem("contact_regions",
                "expected a non-empty array of vertex-index lists, got " + describe(*regions));
    else
      for (std::size_t r = 0; r < regions->size(); ++r) {
        const std::string path = "contact_regions[" + std::to_string(r) + "]";
        const json& list = (*regions)[r];
        if (!list.is_array()) {
          f.problem(path, "expected a list of vertex indices, got " + describe(list));
          continue;
        }
        std::vector<std::uint32_t> region;
        for (std::size_t i = 0; i < list.size(); ++i)
          if (const auto idx = index_at(list[i], path + "[" + std::to_string(i) + "]", f))
            region.push_back(*idx);
        t.contact_regions.push_back(std::move(region));
      }
  }
  if (const auto tips = f.integer(doc, "fingertip_regions", "", true)) {
    if (*tips < 0 || std::size_t(*tips) > t.contact_regions.size())
      f.problem("fingertip_regions", "expected 0 to " + std::to_string(t.contact_regions.size()) +
                                         " (the number of contact regions), got " +
                                         std::to_string(*tips));
    else
      t.fingertip_regions = static_cast<std::uint32_t>(*tips);
  }
  if (problems.size() != before) return std::nullopt;
  return t;
}

long long largest_index(const HandTopology& topology) {
  long long m = -1;
  for (const auto& f : topology.faces)
    for (std::uint32_t i : f) m = std::max<long long>(m, i);
  for (const auto& r : topology.contact_regions)
    for (std::uint32_t i : r) m = std::max<long long>(m, i);
  return m;
}

void write_hand_topology(const std::filesystem::path& file, const HandMesh& mesh) {
  json faces = json::array();
  for (std::size_t i = 0; i + 2 < mesh.faces.size(); i += 3)
    faces.push_back({mesh.faces[i], mesh.faces[i + 1], mesh.faces[i + 2]});
  const json doc = {{"faces", faces},
                    {"contact_regions", mesh.contact_regions},
                    {"fingertip_regions", mesh.fingertip_regions}};
  io::write_text_file_atomic(file, doc.dump() + "\n");
}

}  // namespace copvk::hit
