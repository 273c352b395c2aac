#pragma once
// One bundle reconstructed into one output directory: what `copvk run` does, and what
// `copvk batch` does for each of its bundles, so that the two give the same files.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "copvk/engine/context.h"
#include "hit/bundle.h"
#include "results/progress.h"
#include "solver_options.h"

namespace copvk::cli {

// The options a run takes besides the bundle and the output (shared by run and batch).
struct RunOptions {
  std::string method = "cop", priors = "default";
  SolverOptions solver;
  hit::LoadOptions load;
};

void add_run_options(CLI::App& cmd, RunOptions& options);
// --device and --progress, as run and batch take them.
void add_device_and_progress_options(CLI::App& cmd, std::string& device, std::string& progress);

// What decides a run's result besides the bundle: copvk's version, the method, the solver's
// options as given and the priors file's name and SHA-256. DONE holds it with the bundle's
// SHA-256, so that a batch knows a finished output is the one it would make.
nlohmann::json run_identity(const RunOptions& options);

// Reconstructs `bundle_dir` into `out` (docs/format.md, "Outputs"). Writes DONE last, holding
// {"identity": run_identity(options), "bundle": the bundle's absolute path, "bundle_sha256"}.
// Throws copvk::Error, or Interrupted at Ctrl-C or SIGTERM, leaving `out` as it was.
void run_bundle(const Context& context, const std::filesystem::path& bundle_dir,
                const std::filesystem::path& out, const RunOptions& options,
                results::Progress& progress);

}  // namespace copvk::cli
