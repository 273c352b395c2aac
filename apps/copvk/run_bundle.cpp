#include "run_bundle.h"

#include <chrono>
#include <iostream>
#include <optional>

#include "bench_timing.h"
#include "bundle_options.h"
#include "copvk/cop/cop_run.h"
#include "copvk/engine/error.h"
#include "hit/grasp_priors_file.h"
#include "hit/timeline.h"
#include "interrupt.h"
#include "io/input_file.h"
#include "io/sha256.h"
#include "outputs/run_outputs.h"
#include "results/poses_file.h"
#include "results/run_files.h"
#include "shipped_data.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

// '' asks for rotations spread over SO(3), "default" for the shipped file.
fs::path priors_file(const RunOptions& options) {
  return options.priors == "default" ? shipped_file("priors/epic_synth_priors.json")
                                     : fs::path(options.priors);
}

}  // namespace

void add_run_options(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("--method", o.method, "cop, cop-noprop, dynamic, rigid or homan");
  add_solver_options(cmd, o.solver);
  add_bundle_options(cmd, o.load);
  cmd.add_option("--priors", o.priors,
                 "Stable-grasp priors file (docs/format.md); 'default' for the shipped "
                 "share/copvk/priors/epic_synth_priors.json, '' for rotations spread over SO(3)");
}

void add_device_and_progress_options(CLI::App& cmd, std::string& device, std::string& progress) {
  cmd.add_option("--device", device, "Vulkan device (see `copvk devices`)");
  cmd.add_option("--progress", progress,
                 "auto (a bar on a terminal, else a line per segment visit), bar, lines, jsonl "
                 "(a JSON object per step) or none");
}

nlohmann::json run_identity(const RunOptions& options) {
  nlohmann::json priors = nullptr;
  const fs::path file = priors_file(options);
  if (!options.priors.empty() && fs::is_regular_file(file)) {
    const auto bytes = io::read_input_file(file, "priors file", std::uintmax_t(1) << 30);
    io::Sha256 sha;
    sha.update(bytes.data(), bytes.size());
    priors = {{"file", file.filename().string()}, {"sha256", sha.hex()}};
  }
  return {{"version", COPVK_VERSION},
          {"method", options.method},
          {"solver", options.solver.to_json()},
          {"priors", priors}};
}

void run_bundle(const Context& context, const fs::path& bundle_dir, const fs::path& out_dir,
                const RunOptions& options, results::Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  cop::CopSettings settings = options.solver.parsed();
  const auto method = cop::method_from_name(options.method);
  if (!method) fail_input("--method \"" + options.method + "\": expected " + cop::method_names());
  settings.method = *method;
  const hit::Bundle bundle = hit::load_bundle(bundle_dir, options.load);
  for (const std::string& w : bundle.warnings) std::cerr << "copvk: warning: " << w << "\n";
  // Of the files as read now, not as they may be after a long optimisation.
  const std::string bundle_sha256 = hit::bundle_sha256(bundle, stop_if_interrupted);
  std::optional<cop::GraspPriors> priors;
  const fs::path priors_path = priors_file(options);
  if (options.priors == "default" && !fs::exists(priors_path))
    std::cerr << "copvk: warning: no shipped priors at " << priors_path.string()
              << ": stable grasps start from rotations spread over SO(3)\n";
  else if (!options.priors.empty())
    priors = hit::read_grasp_priors(priors_path);
  settings.priors = priors ? &*priors : nullptr;
  const nlohmann::json identity = run_identity(options);

  results::RunOutput output(out_dir);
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
  info.settings = options.solver.to_json();
  info.settings["method"] = options.method;
  info.settings["scale"] = result.scale_optimised ? "optimised" : "fixed";
  info.settings["coarse_faces"] = result.coarse_faces;
  info.settings["coarse_vertices"] = result.coarse_vertices;
  info.settings["coarse_mesh_error"] = result.coarse_mesh_error;
  info.settings["unseen_hand_frames_fitted"] = result.unseen_hand.size();
  info.settings["priors"] = priors ? priors_path.string() : "none (SO(3) spread)";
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
  output.finish({{"identity", identity},
                 {"bundle", fs::absolute(bundle_dir).lexically_normal().string()},
                 {"bundle_sha256", bundle_sha256}});
  progress.finish("copvk run: " + bundle.name + ": " + std::to_string(bundle.segments.size()) +
                  " segments in " + std::to_string(int(seconds_since(start))) + " s");
}

}  // namespace copvk::cli
