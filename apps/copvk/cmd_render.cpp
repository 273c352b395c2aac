#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "copvk/engine/silhouette_renderer.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/triangle_mesh.h"
#include "number_lists.h"

namespace copvk::cli {
namespace {

struct RenderOptions {
  std::string mesh, intrinsics, size, pose, target, out, grad, device;
  float sigma = 1.64f;
};

// Object mask -> labels: any non-zero channel marks the object.
std::vector<std::uint8_t> target_labels(const std::string& path, std::uint32_t w, std::uint32_t h) {
  io::Image image = io::read_image(path);
  if (std::uint32_t(image.width) != w || std::uint32_t(image.height) != h)
    fail_input(path + ": target mask is " + std::to_string(image.width) + "x" +
               std::to_string(image.height) + ", expected the render size " + std::to_string(w) +
               "x" + std::to_string(h));
  std::vector<std::uint8_t> labels(std::size_t(w) * h, 0);
  for (std::size_t i = 0; i < labels.size(); ++i)
    for (int c = 0; c < image.channels; ++c)
      if (image.pixels[i * image.channels + c] != 0) labels[i] = 1;
  return labels;
}

void run_render(const RenderOptions& o) {
  if (!io::can_write_gray_image(o.out))
    fail_input("--out " + o.out + ": expected a .png, .exr, .tif or .tiff file");
  if (!o.grad.empty() && o.target.empty()) fail_input("--grad needs --target MASK.png");
  const auto k = parse_numbers(o.intrinsics, 4, "--K");
  const auto size = parse_numbers(o.size, 2, "--size");
  const auto pose = parse_numbers(o.pose, 16, "--pose");
  // Above the limit a cast to uint32 would wrap (4294967360 became 64).
  constexpr double kMaxSide = 16384;
  if (size[0] < 1 || size[1] < 1 || size[0] != std::floor(size[0]) ||
      size[1] != std::floor(size[1]) || size[0] > kMaxSide || size[1] > kMaxSide)
    fail_input("--size " + o.size + ": expected two whole numbers W,H from 1 to 16384");

  std::vector<std::string> warnings;
  io::TriangleMesh mesh = io::load_mesh(o.mesh, &warnings);
  for (const auto& w : warnings) std::cerr << "copvk: warning: " << w << "\n";

  RenderSettings settings;
  settings.width = static_cast<std::uint32_t>(size[0]);
  settings.height = static_cast<std::uint32_t>(size[1]);
  settings.sigma_px = o.sigma;
  View view;
  for (int i = 0; i < 16; ++i) view.T_camera_from_object[i] = static_cast<float>(pose[i]);
  view.K = {float(k[0]), float(k[1]), float(k[2]), float(k[3])};
  std::vector<std::uint8_t> labels;
  if (!o.target.empty()) labels = target_labels(o.target, settings.width, settings.height);

  ContextOptions options;
  options.device = o.device;
  Context context(options);
  SilhouetteRenderer renderer(context, mesh.vertices, mesh.faces, settings);
  std::vector<View> views = {view};
  std::vector<float> silhouette;
  if (labels.empty()) {
    silhouette = renderer.render(views);
  } else {
    auto result = renderer.mask_loss(views, labels, MaskLossKind::SumOfSquares, true);
    silhouette = std::move(result.silhouettes);
    if (!o.grad.empty()) {
      const std::vector<double> object = object_frame_gradients(view, result.grad_vertices);
      nlohmann::json grads = nlohmann::json::array();
      for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
        grads.push_back({object[3 * v], object[3 * v + 1], object[3 * v + 2]});
      nlohmann::json doc = {{"loss", result.loss[0]}, {"grad_vertices_obj", grads}};
      io::write_text_file_atomic(o.grad, doc.dump() + "\n");
    }
    std::cout << "loss " << result.loss[0] << "\n";
  }
  io::write_gray_image(o.out, int(settings.width), int(settings.height), silhouette);
  std::cout << "wrote " << o.out << (o.grad.empty() ? "" : " and " + o.grad) << "\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand("render", "Render one soft silhouette (and its gradient)");
  cmd->add_option("--mesh", o->mesh, "Mesh file (.obj, .gltf, .glb)")->required();
  cmd->add_option("--K", o->intrinsics, "Intrinsics fx,fy,cx,cy in pixels")->required();
  cmd->add_option("--size", o->size, "Image size W,H")->required();
  cmd->add_option("--pose", o->pose, "T_camera_from_object, 16 numbers, row-major")->required();
  cmd->add_option("--sigma", o->sigma, "Blur sigma in px^2 (default 1.64)");
  cmd->add_option("--target", o->target, "Target mask image (non-zero = object)");
  cmd->add_option("--out", o->out, "Silhouette output (.png 8-bit, .exr/.tif float)")->required();
  cmd->add_option("--grad", o->grad, "Write {loss, grad_vertices_obj} JSON (needs --target)");
  cmd->add_option("--device", o->device, "Device index or name substring");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace copvk::cli
