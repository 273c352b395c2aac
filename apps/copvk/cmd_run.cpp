#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>

#include "bench_timing.h"
#include "commands.h"
#include "cop/cop_run.h"
#include "cop/grasp_priors_file.h"
#include "cop/run_outputs.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "hit/bundle.h"
#include "interrupt.h"
#include "results/poses_file.h"
#include "results/progress.h"
#include "results/run_files.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

template <typename T>
T parse_choice(const std::string& option, const std::string& text,
               const std::map<std::string, T>& choices) {
  const auto it = choices.find(text);
  if (it != choices.end()) return it->second;
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : ", ") + name;
  fail_input(option + " \"" + text + "\": expected " + names);
}

struct RunArgs {
  std::string bundle, out, method = "cop", select = "iou", order = "circle", scale = "auto",
                           priors = COPVK_DEFAULT_PRIORS, device, progress = "auto";
  cop::CopSettings settings;
};

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Reconstruct the object along a bundle's timeline with COP (or a baseline)");
  auto a = std::make_shared<RunArgs>();
  cop::CopSettings& s = a->settings;
  cmd->add_option("HIT_DIR", a->bundle, "The HIT bundle (docs/format.md)")->required();
  cmd->add_option("-o,--output", a->out, "Output directory (docs/format.md, \"Outputs\")")
      ->required();
  cmd->add_option("--method", a->method, "cop, cop-noprop, dynamic, rigid or homan");
  cmd->add_option("--iters", s.iterations, "Adam steps per segment visit")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--lr", s.learning_rate, "Adam's learning rate")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", s.frames, "Frames sampled per segment");
  cmd->add_option("--lambda-sg", s.lambda_sg, "Weight on E_SG (SPEC.md's is 1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lambda-phys", s.lambda_phys, "Weight on E_push and E_pull (times 0.1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lambda-smooth", s.lambda_smooth,
                  "HOMan's weight on the object's temporal smoothness (per m^2)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--select", a->select, "Best initialisation by mean IoU (iou) or E_mask (mask)");
  cmd->add_option("--order", a->order, "Segment visiting order: circle or forward");
  cmd->add_flag("--unstable-sg", s.unstable_sg, "E_SG in unstable segments too");
  cmd->add_option("--scale", a->scale, "Object scale: auto, optimise or fixed");
  cmd->add_option("--render-size", s.render_size, "Crop render size R")
      ->check(CLI::Range(16, 1024));
  cmd->add_option("--sigma-start", s.sigma_start_256,
                  "Soft-silhouette blur at the first step, px^2 at R = 256")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sigma-end", s.sigma_end_256,
                  "Blur at the last step (falls geometrically), px^2 at R = 256")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--coarse-size", s.coarse_render_size,
                  "Render size of the first --coarse-at of the steps (default: half the render "
                  "size; 0: none)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--coarse-at", s.coarse_fraction, "Fraction of the steps rendered coarse")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--coarse-mesh", s.coarse_mesh_fraction,
                  "Fraction of the object's faces the coarse steps keep (1: the full mesh)")
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_option("--keep", s.keep,
                  "Initialisations kept after --prune-at of the steps (0: all run to the end)");
  cmd->add_option("--prune-at", s.prune_fraction, "Fraction of the steps before dropping")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--priors", a->priors,
                  "Stable-grasp priors file (docs/format.md); '' for rotations spread over SO(3)");
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->add_option("--progress", a->progress, "auto, bar, jsonl or none");
  cmd->callback([a] {
    const auto start = std::chrono::steady_clock::now();
    cop::CopSettings settings = a->settings;
    const auto method = cop::method_from_name(a->method);
    if (!method) fail_input("--method \"" + a->method + "\": expected " + cop::method_names());
    settings.method = *method;
    settings.select = parse_choice<cop::Select>(
        "--select", a->select, {{"iou", cop::Select::Iou}, {"mask", cop::Select::Mask}});
    settings.order = parse_choice<cop::Order>(
        "--order", a->order, {{"circle", cop::Order::Circle}, {"forward", cop::Order::Forward}});
    settings.scale = parse_choice<cop::ScaleMode>("--scale", a->scale,
                                                  {{"auto", cop::ScaleMode::Auto},
                                                   {"optimise", cop::ScaleMode::Optimise},
                                                   {"fixed", cop::ScaleMode::Fixed}});
    results::Progress progress(results::parse_progress_mode(a->progress));
    const hit::Bundle bundle = hit::load_bundle(a->bundle);
    for (const std::string& w : bundle.warnings) std::cerr << "copvk: warning: " << w << "\n";
    // '' asks for the SO(3) spread; the shipped file may be missing from an installed copvk.
    std::optional<cop::GraspPriors> priors;
    if (!a->priors.empty() && (a->priors != COPVK_DEFAULT_PRIORS || fs::exists(a->priors)))
      priors = cop::read_grasp_priors(a->priors);
    settings.priors = priors ? &*priors : nullptr;

    ContextOptions context_options;
    context_options.device = a->device;
    const Context context(context_options);
    const fs::path out = a->out;
    results::begin_output(out);
    const auto result = cop::run_cop(context, bundle, settings, [&](const cop::CopProgress& p) {
      stop_if_interrupted();
      progress.update({"step", p.visit, p.visits,
                       hit::segment_type_name(bundle.segments[p.segment].type), std::size_t(p.step),
                       std::size_t(p.steps), p.starts, p.best_total});
    });
    const double solve_s = seconds_since(start);
    const auto poses = results::complete_poses(bundle, cop::pose_samples(result));
    results::write_poses_json(out / "poses.json", poses);
    results::write_segments_json(out / "segments.json", cop::segment_reports(bundle, result));
    cop::write_overlays(context, bundle, poses, out / "overlays");
    stop_if_interrupted();
    cop::write_scene(bundle, poses, out / "scene.glb");

    results::RunInfo info;
    info.version = COPVK_VERSION;
    info.device = context.device_info().name;
    info.driver = context.device_info().driver;
    info.settings = {{"method", a->method},
                     {"iters", settings.iterations},
                     {"lr", settings.learning_rate},
                     {"frames", settings.frames},
                     {"lambda_sg", settings.lambda_sg},
                     {"lambda_phys", settings.lambda_phys},
                     {"select", a->select},
                     {"order", a->order},
                     {"unstable_sg", settings.unstable_sg},
                     {"scale", result.scale_optimised ? "optimised" : "fixed"},
                     {"render_size", settings.render_size},
                     {"sigma_start_256", settings.sigma_start_256},
                     {"sigma_end_256", settings.sigma_end_256},
                     {"coarse_size", settings.coarse_render_size < 0 ? settings.render_size / 2
                                                                     : settings.coarse_render_size},
                     {"coarse_at", settings.coarse_fraction},
                     {"coarse_mesh", settings.coarse_mesh_fraction},
                     {"coarse_faces", result.coarse_faces},
                     {"coarse_vertices", result.coarse_vertices},
                     {"coarse_mesh_error", result.coarse_mesh_error},
                     {"keep", settings.keep},
                     {"prune_at", settings.prune_fraction},
                     {"priors", priors ? a->priors : "none (SO(3) spread)"}};
    for (std::size_t si = 0; si < result.segments.size(); ++si)
      info.timings_s.emplace_back("segment " + std::to_string(si), result.segments[si].seconds);
    info.timings_s.emplace_back("optimisation", solve_s);
    info.timings_s.emplace_back("total", seconds_since(start));
    results::write_run_json(out / "run.json", info);
    results::write_done(out);
    progress.finish("copvk run: " + std::to_string(bundle.segments.size()) + " segments in " +
                    std::to_string(int(seconds_since(start))) + " s");
    std::cout << "wrote " << out.string() << ": poses.json, segments.json, overlays/, scene.glb\n";
  });
}

}  // namespace copvk::cli
