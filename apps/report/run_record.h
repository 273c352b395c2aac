#pragma once
// What the report shows of one run's output directory (docs/format.md, "Outputs of a run"):
// its segments with every start's energy trace, its overlays, run.json, and the bundle DONE
// names. The metrics against the bundle are added by the caller (eval::evaluate_run).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "eval/run_metrics.h"
#include "results/run_files.h"

namespace copvk::report {

struct RunRecord {
  std::filesystem::path out;
  std::string name;                             // OUT's folder name
  std::optional<std::filesystem::path> bundle;  // from DONE, where it names one
  std::vector<results::SegmentReport> segments;
  std::vector<std::pair<std::int64_t, std::filesystem::path>> overlays;  // by frame number
  nlohmann::json run;  // run.json (null where it is missing)
  std::optional<eval::RunMetrics> metrics;
};

// Reads OUT, which must be a complete run (DONE). Throws copvk::Error (InvalidInput) naming
// the file and the JSON path where segments.json is missing or malformed.
RunRecord read_run_record(const std::filesystem::path& out);

}  // namespace copvk::report
