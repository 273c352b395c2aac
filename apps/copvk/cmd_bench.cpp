#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bench_geometry.h"
#include "bench_timing.h"
#include "bench_views.h"
#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/silhouette_renderer.h"
#include "io/triangle_mesh.h"
#include "shipped_data.h"

namespace copvk::cli {
namespace {

struct BenchOptions {
  std::string mesh;
  std::uint32_t size = 256;
  std::uint32_t batch = 300;
  int repeat = 3;
  std::string device;
  bool profile = false;
};

void run_bench(const BenchOptions& o) {
  std::vector<std::string> warnings;
  io::TriangleMesh mesh = io::load_mesh(o.mesh, &warnings);
  ContextOptions options;
  options.device = o.device;
  Context context(options);
  RenderSettings settings;
  settings.width = settings.height = o.size;
  settings.timestamps = o.profile;
  SilhouetteRenderer renderer(context, mesh.vertices, mesh.faces, settings);
  auto views = crop_views(mesh.vertices, o.size, o.batch, 1);
  // Targets: silhouettes of other rotations, with the middle sixth of rows ignored as a hand
  // would be, so the loss and its gradient are not trivial.
  auto targets = renderer.render(crop_views(mesh.vertices, o.size, o.batch, 2));
  std::vector<std::uint8_t> labels(targets.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::size_t row = (i / o.size) % o.size;
    labels[i] = row >= o.size / 3 && row < o.size / 2 ? 2 : (targets[i] > 0.5f ? 1 : 0);
  }
  // As in an optimiser, the targets are packed once and every step renders against them; the
  // packing is timed on its own.
  const double prepare = median_ms(o.repeat, [&] { renderer.prepare_targets(labels); });
  const MaskTargets prepared = renderer.prepare_targets(labels);
  renderer.mask_loss(views, prepared, MaskLossKind::Normalized);  // warm-up
  const double forward = median_ms(o.repeat, [&] { renderer.render(views); });
  const double both =
      median_ms(o.repeat, [&] { renderer.mask_loss(views, prepared, MaskLossKind::Normalized); });
  const RenderStats& stats = renderer.stats();
  nlohmann::json line = {
      {"bench", "render"},
      {"device", context.device_info().name},
      {"driver", context.device_info().driver},
      {"mesh", std::filesystem::path(o.mesh).filename().string()},
      {"R", o.size},
      {"faces", renderer.face_count()},
      {"B", o.batch},
      {"forward_ms_per_image", forward / o.batch},
      {"backward_ms_per_image", (both - forward) / o.batch},
      {"images_per_s_forward_backward", 1000.0 * o.batch / both},
      {"prepare_targets_ms_per_image", prepare / o.batch},
      {"list_entries_per_image", double(stats.list_entries) / o.batch},
      {"pairs_per_image", double(stats.list_entries) * stats.tile_pixels / o.batch}};
  if (o.profile) {
    nlohmann::json gpu;
    for (const auto& [name, ms] : stats.gpu_ms) gpu[name] = ms / o.batch;
    line["gpu_ms_per_image_forward_backward"] = gpu;
  }
  std::cout << line.dump() << std::endl;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  auto* render = bench->add_subcommand("render", "Soft silhouette forward and backward throughput");
  render->add_option("--mesh", o->mesh, "Mesh file")
      ->default_val(shipped_file("sample_mug.obj").string());
  render->add_option("--size", o->size, "Render size R (R x R)")->default_val(256);
  render->add_option("--batch", o->batch, "Images per batch B")->default_val(300);
  render->add_option("--repeat", o->repeat, "Timed repetitions (median)")->default_val(3);
  render->add_option("--device", o->device, "Device index or name substring");
  render->add_flag("--profile", o->profile, "Add GPU time per shader (timestamp queries)");
  render->callback([o] { run_bench(*o); });
  add_bench_geometry_command(*bench);
}

}  // namespace copvk::cli
