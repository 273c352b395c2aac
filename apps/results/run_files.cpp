#include "results/run_files.h"

#include "copvk/engine/error.h"
#include "io/atomic_file.h"

namespace copvk::results {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kOutputMarker = ".copvk-output";

void begin_output(const fs::path& out) {
  std::error_code ec;
  if (out.empty()) fail_input("-o: expected an output directory, got an empty path");
  // A folder of someone's own files is never written into: only a new or empty one, or an
  // earlier run's output (its marker, or run.json from before the marker existed).
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec))
      fail_input(out.string() + ": exists and is not a directory (expected an output directory)");
    const bool empty = fs::directory_iterator(out, ec) == fs::directory_iterator();
    if (!empty && !fs::exists(out / kOutputMarker, ec) && !fs::exists(out / "run.json", ec))
      fail_input(out.string() +
                 ": a folder that is not a copvk run's output (no .copvk-output or run.json); "
                 "expected a new or empty folder, or an earlier run's output");
  }
  fs::create_directories(out / "overlays", ec);
  if (ec) fail_input(out.string() + ": cannot create the output directory: " + ec.message());
  fs::remove(out / "DONE", ec);
  if (ec)
    fail_input((out / "DONE").string() + ": cannot remove an earlier run's DONE: " + ec.message());
  io::write_text_file_atomic(out / kOutputMarker, "a copvk run's output (docs/format.md)\n");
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

void write_done(const fs::path& out) { io::write_text_file_atomic(out / "DONE", "complete\n"); }

}  // namespace copvk::results
