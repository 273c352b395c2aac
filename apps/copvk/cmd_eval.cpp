#include <filesystem>
#include <iostream>

#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "eval/eval_report.h"
#include "eval/metric_summary.h"
#include "eval/run_metrics.h"
#include "hit/bundle.h"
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
      "Measure a run's poses against its bundle: ADD, rotation/translation error, IoU, SCA");
  auto out = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  auto device = std::make_shared<std::string>();
  cmd->add_option("OUT", *out, "A run's output directory (or a poses.json)")->required();
  cmd->add_option("HIT_DIR", *dir, "The bundle the run was made from")->required();
  cmd->add_option("--json", *json_out, "Also write the metrics as JSON to this file");
  cmd->add_option("--device", *device, "Vulkan device for the IoU renders (see `copvk devices`)");
  cmd->callback([out, dir, json_out, device] {
    const hit::Bundle bundle = hit::load_bundle(*dir);
    const auto poses = results::read_poses_json(poses_file(*out), bundle);
    ContextOptions options;
    options.device = *device;
    const Context context(options);
    const eval::RunMetrics run = eval::evaluate_run(context, bundle, poses);
    const auto summaries = eval::summarise_by_type(run.segments);
    std::cout << eval::eval_table(run, summaries);
    if (!json_out->empty())
      io::write_text_file_atomic(*json_out, eval::eval_json(run, summaries).dump(1) + "\n");
  });
}

}  // namespace copvk::cli
