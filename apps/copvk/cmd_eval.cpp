#include <filesystem>
#include <iostream>

#include "batch_outputs.h"
#include "bundle_options.h"
#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "eval/eval_report.h"
#include "eval/metric_summary.h"
#include "eval/run_metrics.h"
#include "hit/bundle.h"
#include "interrupt.h"
#include "io/atomic_file.h"
#include "results/read_poses.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

// OUT's poses.json; a run directory must hold a complete run (DONE, docs/format.md).
fs::path poses_file(const fs::path& out) {
  if (!fs::is_directory(out)) {
    if (!fs::is_regular_file(out))
      fail_input(out.string() + ": expected a run's output directory or its poses.json");
    return out;
  }
  if (!fs::exists(out / "DONE"))
    fail_input(out.string() +
               ": no DONE file: the run was interrupted or failed, so its poses are incomplete");
  return out / "poses.json";
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval",
      "Measure runs' poses against their bundles: ADD, rotation/translation error, IoU, SCA");
  auto pairs = std::make_shared<std::vector<std::string>>();
  auto json_out = std::make_shared<std::string>();
  auto device = std::make_shared<std::string>();
  auto batches = std::make_shared<std::vector<std::string>>();
  cmd->add_option("OUT HIT_DIR", *pairs,
                  "A run's output directory (or its poses.json) and the bundle it was made "
                  "from; more pairs are summarised together, per category too");
  cmd->add_option("--batch", *batches,
                  "A batch's output directory (copvk batch -o): every finished OUT/<name>/ with "
                  "the bundle its DONE names");
  cmd->add_option("--json", *json_out, "Also write the metrics as JSON to this file");
  cmd->add_option("--device", *device, "Vulkan device for the IoU renders (see `copvk devices`)");
  auto load = std::make_shared<hit::LoadOptions>();
  add_bundle_options(*cmd, *load);
  cmd->callback([pairs, batches, json_out, device, load] {
    for (const std::string& b : *batches)
      for (const auto& [out, bundle] : batch_outputs(b)) {
        pairs->push_back(out.string());
        pairs->push_back(bundle.string());
      }
    if (pairs->empty()) fail_input("eval: expected pairs of OUT HIT_DIR, or --batch OUT");
    if (pairs->size() % 2 != 0)
      fail_input("eval: expected pairs of OUT HIT_DIR; " + pairs->back() + " has no bundle");
    ContextOptions options;
    options.device = *device;
    const Context context(options);
    std::vector<eval::RunMetrics> runs;
    for (std::size_t i = 0; i < pairs->size(); i += 2) {
      const hit::Bundle bundle = hit::load_bundle((*pairs)[i + 1], *load);
      std::vector<std::string> warnings;
      const auto poses =
          results::read_poses_json(poses_file((*pairs)[i]), bundle,
                                   hit::bundle_sha256(bundle, stop_if_interrupted), warnings);
      for (const std::string& w : bundle.warnings) std::cerr << "copvk: warning: " << w << "\n";
      for (const std::string& w : warnings) std::cerr << "copvk: warning: " << w << "\n";
      runs.push_back(eval::evaluate_run(context, bundle, poses));
    }
    const auto summaries = eval::summarise_runs(runs);
    std::cout << eval::eval_table(runs, summaries);
    if (!json_out->empty())
      io::write_text_file_atomic(*json_out, eval::eval_json(runs, summaries).dump(1) + "\n");
  });
}

}  // namespace copvk::cli
