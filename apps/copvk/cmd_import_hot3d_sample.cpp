#include <iostream>

#include "commands.h"
#include "copvk/engine/context.h"
#include "hot3d/import_bundle.h"
#include "interrupt.h"

namespace copvk::cli {
namespace {

void print_report(const hot3d::ImportReport& r, const std::string& output) {
  std::cout << "object: " << r.object_name << " (" << r.object_uid << "), "
            << (r.object_named ? "named by --object" : "the one the hands touch in most frames")
            << "\ncontact frames per object:";
  for (const auto& o : r.objects)
    std::cout << " " << o.name << " " << o.contact_frames << " (" << o.contact_vertices
              << " vertices)";
  for (const auto& uid : r.without_mesh) std::cout << " " << uid << " (no mesh)";
  std::cout << "\ncamera: " << r.camera << " (" << r.projection << " drawn as a pinhole), "
            << r.width << "x" << r.height << "\n";
  for (const auto& [side, counts] : r.in_contact) {
    std::cout << side << " hand in-contact vertices per frame:";
    for (std::size_t n : counts) std::cout << " " << n;
    std::cout << "\n";
  }
  std::cout << "object pixels per frame:";
  for (std::size_t n : r.object_pixels) std::cout << " " << n;
  std::cout << "\nsegments (eq. 1, tau 0.5):";
  for (const auto& s : r.segments) {
    std::cout << " " << hit::segment_type_name(s.type);
    if (s.hand) std::cout << "(" << *s.hand << ")";
    std::cout << " " << s.first << "-" << s.last;
  }
  std::cout << "\nwrote " << output << ": " << r.object_pixels.size() << " frames\n";
}

}  // namespace

void add_import_hot3d_sample_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "import-hot3d-sample",
      "Make a HIT bundle of a HOT3D Quest 3 recording, masks rendered from its real poses "
      "(docs/hot3d_sample.md)");
  struct Args {
    hot3d::ImportOptions options;
    std::string device;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("SEQUENCE_DIR", a->options.sequence,
                  "Recording directory (headset_trajectory.csv, dynamic_objects.csv, "
                  "camera_models.json, umetrack_hand_*)")
      ->required();
  cmd->add_option("-o,--output", a->options.output, "Bundle directory to create (new or empty)")
      ->required();
  cmd->add_option("--object", a->options.object,
                  "Object name or uid (default: the one the hands touch in most frames)");
  cmd->add_option("--objects", a->options.objects,
                  "HOT3D object meshes and models_info.json (default: SEQUENCE_DIR/../../../"
                  "objects/hot3d, where ../shared/data keeps them)");
  cmd->add_option("--camera", a->options.camera, "Camera label (default: the first)");
  cmd->add_option("--scale", a->options.scale,
                  "Render at this fraction of the camera's resolution");
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->callback([a] {
    hot3d::ImportOptions o = a->options;
    if (o.objects.empty()) o.objects = o.sequence / ".." / ".." / ".." / "objects" / "hot3d";
    ContextOptions context_options;
    context_options.device = a->device;
    Context context(context_options);
    const auto report = hot3d::import_hot3d_sample(context, o, [] { stop_if_interrupted(); });
    print_report(report, o.output.string());
  });
}

}  // namespace copvk::cli
