#include <iostream>

#include "commands.h"
#include "copvk/engine/context.h"
#include "results/progress.h"
#include "run_bundle.h"

namespace copvk::cli {
namespace {

struct RunArgs {
  std::string bundle, out, device, progress = "auto";
  RunOptions run;
};

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Reconstruct the object along a bundle's timeline with COP (or a baseline)");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("HIT_DIR", a->bundle, "The HIT bundle (docs/format.md)")->required();
  cmd->add_option("-o,--output", a->out, "Output directory (docs/format.md, \"Outputs\")")
      ->required();
  add_run_options(*cmd, a->run);
  add_device_and_progress_options(*cmd, a->device, a->progress);
  cmd->callback([a] {
    results::Progress progress(results::parse_progress_mode(a->progress));
    ContextOptions context_options;
    context_options.device = a->device;
    const Context context(context_options);
    run_bundle(context, a->bundle, a->out, a->run, progress);
    std::cout << "wrote " << a->out << ": poses.json, segments.json, overlays/, scene.glb\n";
  });
}

}  // namespace copvk::cli
