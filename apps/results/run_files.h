#pragma once
// The rest of a run's output directory (docs/format.md, "Outputs"): segments.json, run.json
// and DONE, which is written last so that an interrupted run never looks complete.
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace copvk::results {

struct InitialisationReport {
  std::string source;  // "prior 3", "yaw 7", "identity", "propagated from segment 1", ...
  double mask = 0, stable_grasp = 0, push = 0, pull = 0, smoothness = 0, hand_prior = 0,
         total = 0;  // final
  double iou = 0;    // mean over the frames
  // Where the bundle has ground-truth object poses: this initialisation's result's ADD
  // (symmetry-aware, metres, over the optimised frames), so a run shows whether the choice or
  // the optimisation missed the truth. Never used by the solver.
  std::optional<double> ground_truth_add_m;
};

struct SegmentReport {
  std::string type;
  std::int64_t first = 0, last = 0;
  std::optional<std::string> hand;
  std::vector<std::int64_t> frames_used;  // the sampled frames optimised
  std::vector<InitialisationReport> initialisations;
  std::size_t chosen = 0;
  std::string reason;  // "highest mean IoU (0.83)", "lowest E_mask (1.2)"
  // The chosen initialisation's corrections of the estimated hand, one per frame used
  // (T_hand_from_corrected_hand, row-major; empty where the hand was not corrected).
  std::vector<std::array<double, 16>> hand_corrections;
};

struct RunInfo {
  std::string version, device, driver;
  nlohmann::json settings;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> timings_s;
};

// Makes OUT and OUT/overlays, marks OUT as a copvk output (.copvk-output) and removes a DONE
// left by an earlier run, before anything else. Refuses an empty path, and a non-empty OUT that
// is not an earlier run's output (neither the marker nor run.json).
void begin_output(const std::filesystem::path& out);
void write_segments_json(const std::filesystem::path& file,
                         const std::vector<SegmentReport>& segments);
void write_run_json(const std::filesystem::path& file, const RunInfo& run);
void write_done(const std::filesystem::path& out);

}  // namespace copvk::results
