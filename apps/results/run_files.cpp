#include "results/run_files.h"

#include <fstream>

#include "copvk/engine/error.h"
#include "io/atomic_file.h"

namespace copvk::results {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kOutputMarker = ".copvk-output";

namespace {

const fs::path& non_empty(const fs::path& out) {
  if (out.empty()) fail_input("-o: expected an output directory, got an empty path");
  return out;
}

// Before .copvk-output existed, an output was known by its run.json.
std::string output_marker(const fs::path& out) {
  std::error_code ec;
  return fs::exists(out / kOutputMarker, ec) || !fs::exists(out / "run.json", ec) ? kOutputMarker
                                                                                  : "run.json";
}

}  // namespace

RunOutput::RunOutput(const fs::path& out) : staged_(non_empty(out), output_marker(out)) {
  std::error_code ec;
  fs::create_directories(dir() / "overlays", ec);
  if (ec) fail_input(dir().string() + ": cannot create overlays/: " + ec.message());
  io::write_text_file_atomic(dir() / kOutputMarker, "a copvk run's output (docs/format.md)\n");
}

void RunOutput::finish(const nlohmann::json& record) {
  write_done(dir(), record);
  staged_.commit();
}

void write_segments_json(const fs::path& file, const std::vector<SegmentReport>& segments) {
  json list = json::array();
  for (const SegmentReport& s : segments) {
    if (s.initialisations.empty() || s.chosen >= s.initialisations.size())
      fail_input("segments.json: segment " + std::to_string(list.size()) +
                 " has no chosen initialisation");
    json inits = json::array();
    for (const InitialisationReport& i : s.initialisations) {
      json init = {{"source", i.source},
                   {"energies",
                    {{"mask", i.mask},
                     {"stable_grasp", i.stable_grasp},
                     {"push", i.push},
                     {"pull", i.pull},
                     {"smoothness", i.smoothness},
                     {"hand_prior", i.hand_prior},
                     {"total", i.total}}},
                   {"iou", i.iou}};
      if (i.ground_truth_add_m) init["ground_truth_add_m"] = *i.ground_truth_add_m;
      init["energy_trace"] = i.energy_trace;
      inits.push_back(init);
    }
    json segment = {{"type", s.type},
                    {"first", s.first},
                    {"last", s.last},
                    {"hand", s.hand ? json(*s.hand) : json(nullptr)},
                    {"frames_used", s.frames_used},
                    {"initialisations", inits},
                    {"chosen", s.chosen},
                    {"reason", s.reason}};
    if (!s.hand_corrections.empty()) segment["hand_corrections"] = s.hand_corrections;
    list.push_back(segment);
  }
  io::write_text_file_atomic(file, json{{"copvk_segments", 1}, {"segments", list}}.dump(1) + "\n");
}

void write_run_json(const fs::path& file, const RunInfo& run) {
  json timings = json::object();
  for (const auto& [name, seconds] : run.timings_s) timings[name] = seconds;
  io::write_text_file_atomic(file, json{{"copvk_run", 1},
                                        {"version", run.version},
                                        {"device", run.device},
                                        {"driver", run.driver},
                                        {"settings", run.settings},
                                        {"seed", run.seed},
                                        {"timings_s", timings}}
                                           .dump(1) +
                                       "\n");
}

void write_done(const fs::path& out, const nlohmann::json& record) {
  io::write_text_file_atomic(out / "DONE", record.is_null() ? "complete\n" : record.dump(1) + "\n");
}

json read_done(const fs::path& out) {
  std::ifstream in(out / "DONE");
  if (!in) return nullptr;
  json done = json::parse(in, nullptr, /*allow_exceptions=*/false);
  return done.is_discarded() ? json(nullptr) : done;
}

bool write_failed(const fs::path& out, const nlohmann::json& record) {
  std::error_code ec;
  const bool fresh = !fs::exists(out, ec) || (fs::is_directory(out, ec) && fs::is_empty(out, ec));
  if (!fresh && !(fs::is_directory(out, ec) && fs::exists(out / output_marker(out), ec)))
    return false;
  fs::create_directories(out, ec);
  if (ec) return false;
  if (fresh)
    io::write_text_file_atomic(out / kOutputMarker, "a copvk run's output (docs/format.md)\n");
  fs::remove(out / "DONE", ec);
  io::write_text_file_atomic(out / "FAILED", record.dump(1) + "\n");
  return true;
}

}  // namespace copvk::results
