#include <CLI/CLI.hpp>

#include <iostream>
#include <new>

#include "commands.h"
#include "copvk/engine/error.h"
#include "exit_codes.h"
#include "interrupt.h"

int main(int argc, char** argv) {
  CLI::App app{"copvk: object poses along hand interaction timelines, on any Vulkan device"};
  app.require_subcommand(1);
  // Every option's --help line shows its default; subcommands inherit this when created.
  app.option_defaults()->always_capture_default();
  copvk::cli::add_devices_command(app);
  copvk::cli::add_render_command(app);
  copvk::cli::add_bench_command(app);
  copvk::cli::add_validate_command(app);
  copvk::cli::add_timelines_command(app);
  copvk::cli::add_mano_topology_command(app);
  copvk::cli::add_synth_command(app);
  copvk::cli::add_umetrack_overlay_command(app);
  copvk::cli::add_grasps_command(app);
  copvk::cli::add_import_hot3d_sample_command(app);
  copvk::cli::add_eval_command(app);
  copvk::cli::add_run_command(app);
  copvk::cli::add_batch_command(app);
  copvk::cli::add_report_command(app);
  copvk::cli::add_priors_command(app);
  copvk::cli::add_hitbench_command(app);
  copvk::cli::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const copvk::cli::Interrupted&) {
    std::cerr << "copvk: interrupted\n";
    return copvk::cli::kExitInterrupted;
  } catch (const copvk::cli::BatchIncomplete& e) {
    std::cerr << "copvk: " << e.what() << "\n";
    return copvk::cli::kExitBatchIncomplete;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : copvk::cli::kExitInvalidInput;
  } catch (const copvk::Error& e) {
    std::cerr << "copvk: error: " << e.what() << "\n";
    return copvk::cli::exit_code(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "copvk: error: out of memory (inputs within docs/format.md's limits can still "
                 "need more than this machine has; try a smaller --render-size or --frames)\n";
    return copvk::cli::kExitOutOfMemory;
  } catch (const std::exception& e) {
    std::cerr << "copvk: error: internal error, please report it: " << e.what() << "\n";
    return copvk::cli::kExitInternal;
  }
  return 0;
}
