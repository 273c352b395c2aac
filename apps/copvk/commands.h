#pragma once
#include <CLI/CLI.hpp>

namespace copvk::cli {
// Each registers one subcommand and its handler on the app.
void add_devices_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_timelines_command(CLI::App& app);
void add_mano_topology_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_umetrack_overlay_command(CLI::App& app);
void add_grasps_command(CLI::App& app);
void add_import_hot3d_sample_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_batch_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_priors_command(CLI::App& app);
void add_hitbench_command(CLI::App& app);
}  // namespace copvk::cli
