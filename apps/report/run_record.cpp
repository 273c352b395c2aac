#include "report/run_record.h"

#include <algorithm>
#include <charconv>
#include <fstream>

#include "copvk/engine/error.h"

namespace copvk::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) fail_input(file.string() + ": cannot be read");
  json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) fail_input(file.string() + ": not valid JSON");
  return doc;
}

// The member `key` of `object` (at JSON path `where`) as T; a clear error otherwise.
template <typename T>
T member(const json& object, const std::string& key, const fs::path& file,
         const std::string& where) {
  if (!object.is_object() || !object.contains(key))
    fail_input(file.string() + ": " + where + "." + key + ": missing");
  try {
    return object.at(key).get<T>();
  } catch (const json::exception&) {
    fail_input(file.string() + ": " + where + "." + key + ": unexpected type");
  }
}

results::SegmentReport segment(const json& s, const fs::path& file, const std::string& where) {
  results::SegmentReport r;
  r.type = member<std::string>(s, "type", file, where);
  r.first = member<std::int64_t>(s, "first", file, where);
  r.last = member<std::int64_t>(s, "last", file, where);
  if (s.contains("hand") && s["hand"].is_string()) r.hand = s["hand"].get<std::string>();
  r.frames_used = member<std::vector<std::int64_t>>(s, "frames_used", file, where);
  r.chosen = member<std::size_t>(s, "chosen", file, where);
  r.reason = member<std::string>(s, "reason", file, where);
  const json inits = member<json>(s, "initialisations", file, where);
  if (!inits.is_array())
    fail_input(file.string() + ": " + where + ".initialisations: expected a list");
  for (std::size_t i = 0; i < inits.size(); ++i) {
    const std::string at = where + ".initialisations[" + std::to_string(i) + "]";
    results::InitialisationReport init;
    init.source = member<std::string>(inits[i], "source", file, at);
    init.total = member<json>(inits[i], "energies", file, at).value("total", 0.0);
    init.iou = member<double>(inits[i], "iou", file, at);
    if (inits[i].contains("ground_truth_add_m") && inits[i]["ground_truth_add_m"].is_number())
      init.ground_truth_add_m = inits[i]["ground_truth_add_m"].get<double>();
    if (inits[i].contains("energy_trace"))
      init.energy_trace = member<std::vector<float>>(inits[i], "energy_trace", file, at);
    r.initialisations.push_back(std::move(init));
  }
  if (r.chosen >= r.initialisations.size())
    fail_input(file.string() + ": " + where + ".chosen: " + std::to_string(r.chosen) +
               " is not an initialisation's index");
  return r;
}

}  // namespace

RunRecord read_run_record(const fs::path& out) {
  if (!fs::is_directory(out)) fail_input(out.string() + ": expected a run's output directory");
  if (!fs::exists(out / "DONE"))
    fail_input(out.string() + ": no DONE file: the run was interrupted or failed");
  RunRecord record;
  record.out = out;
  record.name = out.lexically_normal().filename().string();
  if (record.name.empty()) record.name = out.lexically_normal().parent_path().filename().string();
  const json done = results::read_done(out);
  if (done.is_object() && done.contains("bundle") && done["bundle"].is_string())
    record.bundle = fs::path(done["bundle"].get<std::string>());
  const fs::path segments_file = out / "segments.json";
  const json doc = read_json(segments_file);
  const json segments = member<json>(doc, "segments", segments_file, "$");
  if (!segments.is_array()) fail_input(segments_file.string() + ": $.segments: expected a list");
  for (std::size_t i = 0; i < segments.size(); ++i)
    record.segments.push_back(
        segment(segments[i], segments_file, "$.segments[" + std::to_string(i) + "]"));
  if (fs::exists(out / "run.json")) record.run = read_json(out / "run.json");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out / "overlays", ec)) {
    // Overlays are named by frame number (docs/format.md); anything else there is not one.
    const std::string stem = entry.path().stem().string();
    std::int64_t frame = 0;
    const auto [end, error] = std::from_chars(stem.data(), stem.data() + stem.size(), frame);
    if (entry.path().extension() != ".png" || error != std::errc() ||
        end != stem.data() + stem.size())
      continue;
    record.overlays.emplace_back(frame, entry.path());
  }
  std::sort(record.overlays.begin(), record.overlays.end());
  return record;
}

}  // namespace copvk::report
