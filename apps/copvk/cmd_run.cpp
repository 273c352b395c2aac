#include <chrono>
#include <filesystem>
#include <iostream>

#include "bench_timing.h"
#include "bundle_options.h"
#include "commands.h"
#include "copvk/cop/cop_run.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "hit/bundle.h"
#include "hit/grasp_priors_file.h"
#include "hit/timeline.h"
#include "interrupt.h"
#include "outputs/run_outputs.h"
#include "results/poses_file.h"
#include "results/progress.h"
#include "results/run_files.h"
#include "shipped_data.h"
#include "solver_options.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string bundle, out, method = "cop", priors = "default", device, progress = "auto";
  SolverOptions solver;
  hit::LoadOptions load;
};

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Reconstruct the object along a bundle's timeline with COP (or a baseline)");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("HIT_DIR", a->bundle, "The HIT bundle (docs/format.md)")->required();
  cmd->add_option("-o,--output", a->out, "Output directory (docs/format.md, \"Outputs\")")
      ->required();
  cmd->add_option("--method", a->method, "cop, cop-noprop, dynamic, rigid or homan");
  add_solver_options(*cmd, a->solver);
  add_bundle_options(*cmd, a->load);
  cmd->add_option("--priors", a->priors,
                  "Stable-grasp priors file (docs/format.md); 'default' for the shipped "
                  "share/copvk/priors/epic_synth_priors.json, '' for rotations spread over SO(3)")
      ->capture_default_str();
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->add_option("--progress", a->progress,
                  "auto (a bar on a terminal, else a line per segment visit), bar, lines, jsonl (a "
                  "JSON object per step) or none");
  cmd->callback([a] {
    const auto start = std::chrono::steady_clock::now();
    cop::CopSettings settings = a->solver.parsed();
    const auto method = cop::method_from_name(a->method);
    if (!method) fail_input("--method \"" + a->method + "\": expected " + cop::method_names());
    settings.method = *method;
    results::Progress progress(results::parse_progress_mode(a->progress));
    const hit::Bundle bundle = hit::load_bundle(a->bundle, a->load);
    for (const std::string& w : bundle.warnings) std::cerr << "copvk: warning: " << w << "\n";
    // Of the files as read now, not as they may be after a long optimisation.
    const std::string bundle_sha256 = hit::bundle_sha256(bundle, stop_if_interrupted);
    // '' asks for the SO(3) spread.
    std::optional<cop::GraspPriors> priors;
    const fs::path priors_file = a->priors == "default"
                                     ? shipped_file("priors/epic_synth_priors.json")
                                     : fs::path(a->priors);
    if (a->priors == "default" && !fs::exists(priors_file))
      std::cerr << "copvk: warning: no shipped priors at " << priors_file.string()
                << ": stable grasps start from rotations spread over SO(3)\n";
    else if (!a->priors.empty())
      priors = hit::read_grasp_priors(priors_file);
    settings.priors = priors ? &*priors : nullptr;

    ContextOptions context_options;
    context_options.device = a->device;
    const Context context(context_options);
    results::RunOutput output(a->out);
    const fs::path& out = output.dir();
    const cop::Timeline timeline = hit::timeline(bundle);
    const auto result = cop::run_cop(context, timeline, settings, [&](const cop::CopProgress& p) {
      stop_if_interrupted();
      progress.update({p.visit, p.visits, p.segment,
                       hit::segment_type_name(bundle.segments[p.segment].type), std::size_t(p.step),
                       std::size_t(p.steps), p.starts, p.best_total});
    });
    const double solve_s = seconds_since(start);
    const auto poses = cop::complete_poses(timeline, cop::pose_samples(result));
    results::write_poses_json(out / "poses.json", poses, {bundle.name, bundle_sha256});
    results::write_segments_json(out / "segments.json", outputs::segment_reports(bundle, result));
    outputs::write_overlays(context, bundle, poses, out / "overlays", stop_if_interrupted);
    outputs::write_scene(bundle, poses, out / "scene.glb");

    results::RunInfo info;
    info.version = COPVK_VERSION;
    info.device = context.device_info().name;
    info.driver = context.device_info().driver;
    info.settings = a->solver.to_json();
    info.settings["method"] = a->method;
    info.settings["scale"] = result.scale_optimised ? "optimised" : "fixed";
    info.settings["coarse_faces"] = result.coarse_faces;
    info.settings["coarse_vertices"] = result.coarse_vertices;
    info.settings["coarse_mesh_error"] = result.coarse_mesh_error;
    info.settings["unseen_hand_frames_fitted"] = result.unseen_hand.size();
    info.settings["priors"] = priors ? priors_file.string() : "none (SO(3) spread)";
    const auto up = hit::world_up_or_z(bundle);
    info.settings["world_up"] = {{"direction", up}, {"declared", bundle.world_up.has_value()}};
    nlohmann::json resting = nlohmann::json::array();
    for (const cop::RestingOrientation& o : result.resting)
      resting.push_back({{"name", o.name},
                         {"probability", o.probability},
                         {"down_in_object", {o.down.x(), o.down.y(), o.down.z()}}});
    info.settings["static_orientations"] = resting;
    for (std::size_t si = 0; si < result.segments.size(); ++si)
      info.timings_s.emplace_back("segment " + std::to_string(si), result.segments[si].seconds);
    info.timings_s.emplace_back("unseen-hand frames", result.unseen_hand_seconds);
    info.timings_s.emplace_back("optimisation", solve_s);
    info.timings_s.emplace_back("total", seconds_since(start));
    results::write_run_json(out / "run.json", info);
    output.finish();
    progress.finish("copvk run: " + std::to_string(bundle.segments.size()) + " segments in " +
                    std::to_string(int(seconds_since(start))) + " s");
    std::cout << "wrote " << a->out << ": poses.json, segments.json, overlays/, scene.glb\n";
  });
}

}  // namespace copvk::cli
