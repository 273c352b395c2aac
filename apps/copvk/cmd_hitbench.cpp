#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "bench_timing.h"
#include "commands.h"
#include "copvk/cop/cop_run.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "eval/run_metrics.h"
#include "hand_model_option.h"
#include "hit/grasp_priors_file.h"
#include "hit/timeline.h"
#include "hitbench/bench_report.h"
#include "hitbench/bench_set.h"
#include "interrupt.h"
#include "io/atomic_file.h"
#include "outputs/run_outputs.h"
#include "results/poses_file.h"
#include "results/run_files.h"
#include "shipped_data.h"
#include "solver_options.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

const char* kSharedObjects = "../shared/data/objects/epic";
const char* kSharedTimelines = "../shared/data/timelines/epic_hit.json";

struct HitbenchArgs {
  std::string out = "hitbench", methods = "cop,cop-noprop,dynamic,rigid,homan", noise = "low",
              objects = "default", timelines = "default", priors = "default", device,
              object_frame = "as-given", world_up = "z", hand_model;
  hitbench::BenchSetOptions set;
  SolverOptions solver;
};

std::vector<cop::Method> parse_methods(const std::string& list) {
  std::vector<cop::Method> out;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    const auto m = cop::method_from_name(name);
    if (!m) fail_input("--methods: \"" + name + "\": expected " + cop::method_names());
    out.push_back(*m);
  }
  if (out.empty()) fail_input("--methods: expected at least one method");
  return out;
}

// "default": `shared` where it exists, else none; "": none; anything else must exist.
std::optional<fs::path> data_path(const std::string& option, const std::string& value,
                                  const char* shared) {
  if (value == "default")
    return fs::exists(shared) ? std::optional<fs::path>(shared) : std::nullopt;
  if (value.empty()) return std::nullopt;
  if (!fs::exists(value)) fail_input(option + " " + value + ": no such file or directory");
  return fs::path(value);
}

}  // namespace

void add_hitbench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "hitbench",
      "Generate a fixed set of timelines, run every method on them, evaluate, and write tables "
      "shaped like the paper's");
  auto a = std::make_shared<HitbenchArgs>();
  cmd->add_option("-o,--output", a->out, "Output directory (must not exist or be empty)");
  cmd->add_option("--hits", a->set.hits, "Timelines, categories in turn")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", a->set.seed, "First generator seed");
  cmd->add_option("--methods", a->methods,
                  "Comma-separated: cop, cop-noprop, dynamic, rigid, homan");
  cmd->add_option("--noise", a->noise, "Generator noise: none, low, default or high");
  cmd->add_option("--length", a->set.frames, "Frames per timeline, before inserted transitions")
      ->check(CLI::Range(16, 2000));
  cmd->add_option("--image-scale", a->set.image_scale, "Rendered fraction of the camera's size")
      ->check(CLI::Range(0.05, 1.0));
  cmd->add_option("--objects", a->objects,
                  std::string("Folder of CATEGORY.obj CAD templates (default ") + kSharedObjects +
                      " where present; '' for the generator's objects)");
  cmd->add_option("--timelines", a->timelines,
                  std::string("Published timelines to draw shapes from (default ") +
                      kSharedTimelines + " where present; '' for the generator's default)");
  cmd->add_option("--object-frame", a->object_frame,
                  "as-given, or random: every mesh written in a random frame, the truth with it "
                  "(the shipped priors then fit no mesh: give --priors '')")
      ->check(CLI::IsMember({"as-given", "random"}));
  cmd->add_option("--world-up", a->world_up,
                  "z, or random: every world turned at random, world.up saying where up went")
      ->check(CLI::IsMember({"z", "random"}));
  cmd->add_option("--hand-model", a->hand_model, kHandModelHelp);
  cmd->add_option("--fingers-off", a->set.fingers_off,
                  "Chance that each of the middle, ring and pinky fingers stays off the object "
                  "in a grasp (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--priors", a->priors,
                  "Stable-grasp priors (default: the shipped ones with CAD templates, the SO(3) "
                  "spread with generated objects)");
  add_solver_options(*cmd, a->solver);
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->callback([a] {
    const auto methods = parse_methods(a->methods);
    const cop::CopSettings solver = a->solver.parsed();
    hitbench::BenchSetOptions set = a->set;
    set.noise = synth::parse_noise_level(a->noise);
    set.objects = data_path("--objects", a->objects, kSharedObjects);
    set.timelines = data_path("--timelines", a->timelines, kSharedTimelines);
    set.random_object_frame = a->object_frame == "random";
    set.random_world_up = a->world_up == "random";
    set.hand_model = load_hand_model(a->hand_model);
    std::optional<cop::GraspPriors> priors;
    const std::string priors_file =
        a->priors == "default"
            ? (set.objects ? shipped_file("priors/epic_synth_priors.json").string() : "")
            : a->priors;
    if (!priors_file.empty()) priors = hit::read_grasp_priors(priors_file);
    const fs::path out = a->out;
    if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
      fail_input(out.string() + ": exists and is not an empty directory");

    ContextOptions context_options;
    context_options.device = a->device;
    const Context context(context_options);
    set.directory = out / "hits";
    fs::create_directories(set.directory);
    const auto hits = hitbench::generate_bench_set(context, set, [](std::size_t i, std::size_t n) {
      stop_if_interrupted();
      std::fprintf(stderr, "copvk hitbench: generating timeline %zu/%zu\n", i + 1, n);
    });

    std::vector<hitbench::MethodResult> results;
    for (cop::Method m : methods) {
      hitbench::MethodResult r;
      r.method = cop::method_name(m);
      cop::CopSettings settings = solver;
      settings.method = m;
      settings.priors = priors ? &*priors : nullptr;
      for (std::size_t i = 0; i < hits.size(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        const hit::Bundle bundle = hit::load_bundle(hits[i].bundle);
        const cop::Timeline timeline = hit::timeline(bundle);
        const auto run = cop::run_cop(context, timeline, settings,
                                      [](const cop::CopProgress&) { stop_if_interrupted(); });
        const auto poses = cop::complete_poses(timeline, cop::pose_samples(run));
        const fs::path dir = out / "runs" / r.method / hits[i].name;
        fs::create_directories(dir);
        results::write_poses_json(dir / "poses.json", poses,
                                  {bundle.name, hit::bundle_sha256(bundle)});
        const auto reports = outputs::segment_reports(bundle, run);
        results::write_segments_json(dir / "segments.json", reports);
        results::write_done(dir);
        for (std::size_t s = 0; s < run.segments.size(); ++s)
          r.times.push_back({bundle.segments[s].type, run.segments[s].seconds});
        r.runs.push_back(eval::evaluate_run(context, bundle, poses));
        const auto choices =
            hitbench::segment_choices(bundle.segments, reports, r.runs.back().diameter_m);
        r.choices.insert(r.choices.end(), choices.begin(), choices.end());
        std::fprintf(stderr, "copvk hitbench: %s %zu/%zu (%s): %.1f s\n", r.method.c_str(), i + 1,
                     hits.size(), hits[i].category.c_str(), seconds_since(start));
      }
      results.push_back(std::move(r));
    }

    const auto& c = a->solver.settings;
    const int coarse_size = cop::coarse_render_size(c);
    // Paths may be long: a stream, not a fixed buffer, so that nothing is cut off.
    std::ostringstream line;
    const auto percent = [](double fraction) {
      return static_cast<long>(std::lround(100 * fraction));
    };
    line << hits.size() << " timelines from seed " << set.seed << ", noise " << a->noise << ", "
         << set.frames
         << " frames each; objects: " << (set.objects ? set.objects->string() : "generated")
         << "; timeline shapes: "
         << (set.timelines ? set.timelines->string() : "the generator's default")
         << "; priors: " << (priors_file.empty() ? "SO(3) spread" : priors_file)
         << ". Per segment: " << c.frames << " frames, " << c.iterations
         << " steps, R = " << c.render_size << " (the first "
         << (coarse_size > 0 ? percent(c.coarse_fraction) : 0)
         << " % of the steps at R = " << coarse_size << " on " << percent(c.coarse_mesh_fraction)
         << " % of the object's faces), " << c.keep << " initialisations kept after "
         << percent(c.prune_fraction) << " % of the steps; weights lambda_SG " << c.lambda_sg
         << ", lambda_phys " << c.lambda_phys << " (in unstable segments "
         << c.lambda_phys_unstable.value_or(c.lambda_phys) << "); best start by "
         << a->solver.select << ", segments visited in " << a->solver.order
         << " order, static poses into unstable segments "
         << (solver.into_unstable == cop::IntoUnstable::WithHand ? "moving with the hand"
                                                                 : "at rest")
         << ". Device: " << context.device_info().name << ".";
    nlohmann::json settings = a->solver.to_json();
    settings.update({{"hits", hits.size()},
                     {"seed", set.seed},
                     {"noise", a->noise},
                     {"length", set.frames},
                     {"image_scale", set.image_scale},
                     {"objects", set.objects ? set.objects->string() : ""},
                     {"timelines", set.timelines ? set.timelines->string() : ""},
                     {"object_frame", a->object_frame},
                     {"world_up", a->world_up},
                     {"hand_model", a->hand_model.empty() ? "copvk" : a->hand_model},
                     {"fingers_off", set.fingers_off},
                     {"priors", priors_file},
                     {"device", context.device_info().name}});
    const std::string markdown = hitbench::bench_markdown(hits, results, line.str());
    io::write_text_file_atomic(out / "hitbench.json",
                               hitbench::bench_json(hits, results, settings).dump(1) + "\n");
    io::write_text_file_atomic(out / "hitbench.md", markdown);
    std::cout << markdown << "\nwrote " << (out / "hitbench.md").string() << " and "
              << (out / "hitbench.json").string() << "\n";
  });
}

}  // namespace copvk::cli
