#pragma once
// The COP solver's command-line options, shared by `copvk run` and `copvk hitbench`.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "copvk/cop/cop_run.h"

namespace copvk::cli {

struct SolverOptions {
  cop::CopSettings settings;
  bool paper_energies = false;  // the paper's weights and terms everywhere (docs/method.md)
  double hand_sigma_deg = 5;    // cop::HandCorrectionPrior::sigma_rad, in degrees
  std::string select = "iou", order = "circle", scale = "auto", into_unstable = "rest",
              unseen_hand = "fit", tracked_start = "on", static_starts = "resting",
              correct_hand = "on";

  // `settings` with the named choices parsed (a clear error names the option and the choices).
  cop::CopSettings parsed() const;
  // The options as given, for run.json and hitbench.json.
  nlohmann::json to_json() const;
};

void add_solver_options(CLI::App& cmd, SolverOptions& options);

}  // namespace copvk::cli
