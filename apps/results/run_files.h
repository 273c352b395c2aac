#pragma once
// A run's output directory (docs/format.md, "Outputs") and its files besides poses and
// overlays: segments.json, run.json and DONE, written last.
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/staged_directory.h"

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
  std::vector<float> energy_trace;  // the total energy at each step (SolvedStart::energy_trace)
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

// A run's output directory, written whole (io/staged_directory.h): the run writes into dir(),
// and OUT holds the earlier run's complete output, untouched, until finish() replaces it. A
// failed or interrupted run leaves OUT as it was; a finished one holds no earlier run's file.
class RunOutput {
 public:
  // Refuses an empty path, a non-empty OUT that is not an earlier run's output (neither
  // .copvk-output nor, from before the marker, run.json), and an OUT another run is writing.
  // Makes dir() with overlays/ and the marker.
  explicit RunOutput(const std::filesystem::path& out);

  const std::filesystem::path& dir() const { return staged_.path(); }
  // Writes DONE, last (holding `record` as JSON where it is given, else "complete"), and puts
  // the output in OUT's place.
  void finish(const nlohmann::json& record = {});

 private:
  io::StagedDirectory staged_;
};
void write_segments_json(const std::filesystem::path& file,
                         const std::vector<SegmentReport>& segments);
void write_run_json(const std::filesystem::path& file, const RunInfo& run);
void write_done(const std::filesystem::path& out, const nlohmann::json& record = {});
// OUT/DONE's record (null where DONE is missing or not JSON: an output of an earlier build).
nlohmann::json read_done(const std::filesystem::path& out);
// Marks OUT as an output whose run failed: OUT/FAILED holds `record` and OUT/DONE is removed,
// so that eval refuses it and a later run replaces it. OUT is made, with the output marker,
// where it is missing or empty. Returns false, writing nothing, where OUT is not a run's output.
bool write_failed(const std::filesystem::path& out, const nlohmann::json& record);

}  // namespace copvk::results
