#include <iostream>

#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "hand_model_option.h"
#include "interrupt.h"
#include "synth/generator.h"
#include "synth/objects.h"

namespace copvk::cli {

void add_synth_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "synth",
      "Generate a HIT bundle of a synthetic hand interaction timeline with exact ground "
      "truth (docs/synthetic.md)");
  struct Args {
    synth::SynthOptions options;
    std::string output, object, timeline, timeline_from,
        noise = "default", hand, hand_model, device, object_frame = "as-given", world_up = "z",
        mesh_up = "z";
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "Bundle directory to create (new or empty)")
      ->required();
  cmd->add_option("--seed", a->options.seed, "Random seed (same seed, same bundle)");
  cmd->add_option("--object", a->object,
                  "Object mesh (OBJ/glTF, z up); default: the category's generated object");
  cmd->add_option("--mesh-units", a->options.mesh_units, "Units of --object: m, cm or mm");
  cmd->add_option("--category", a->options.category,
                  "Object category (bottle, bowl, can, cup, glass, mug, pan, plate, saucepan)");
  cmd->add_option("--timeline", a->timeline,
                  "Segments, e.g. static:30,unstable:25,stable:45 or static,unstable,stable");
  cmd->add_option("--timeline-from", a->timeline_from,
                  "Sample a timeline's segment types and lengths from a published file "
                  "(EPIC-HIT / HOT3D-HIT JSON)");
  cmd->add_option("--noise", a->noise, "none, low, default or high");
  cmd->add_flag("--instance-mismatch", a->options.instance_mismatch,
                "Ground-truth object differs from the template given to the solver");
  cmd->add_option("--frames", a->options.frames, "Frames of the timeline");
  cmd->add_option("--camera", a->options.camera, "epic (854x480) or hot3d (1408x1408)");
  cmd->add_option("--scale", a->options.image_scale,
                  "Render at this fraction of the camera's resolution (quick experiments)");
  cmd->add_option("--hand", a->hand, "left or right: the hand of grasps the timeline leaves open");
  cmd->add_option("--hand-model", a->hand_model, kHandModelHelp);
  cmd->add_option("--fingers-off", a->options.fingers_off,
                  "Chance that each of the middle, ring and pinky fingers stays off the object "
                  "in a grasp (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--mesh-up", a->mesh_up, "x, y or z: the axis of --object that points up");
  cmd->add_option("--object-frame", a->object_frame,
                  "as-given, or random: the mesh written in a random frame, the truth with it");
  cmd->add_option("--world-up", a->world_up,
                  "z, or random: the world turned at random, world.up saying where up went");
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->callback([a] {
    synth::SynthOptions o = a->options;
    o.output = a->output;
    if (!a->object.empty()) o.object_mesh = a->object;
    if (!a->timeline.empty()) o.timeline = a->timeline;
    if (!a->timeline_from.empty()) o.timeline_from = a->timeline_from;
    o.noise = synth::parse_noise_level(a->noise);
    if (!a->hand.empty()) {
      if (a->hand != "left" && a->hand != "right")
        fail_input("--hand \"" + a->hand + "\": expected left or right");
      o.hand = a->hand == "left" ? HandSide::Left : HandSide::Right;
    }
    o.hand_model = load_hand_model(a->hand_model);
    if (a->object_frame != "as-given" && a->object_frame != "random")
      fail_input("--object-frame \"" + a->object_frame + "\": expected as-given or random");
    if (a->mesh_up != "x" && a->mesh_up != "y" && a->mesh_up != "z")
      fail_input("--mesh-up \"" + a->mesh_up + "\": expected x, y or z");
    o.mesh_up = Eigen::Vector3d::Unit(a->mesh_up[0] - 'x');
    if (a->world_up != "z" && a->world_up != "random")
      fail_input("--world-up \"" + a->world_up + "\": expected z or random");
    o.random_object_frame = a->object_frame == "random";
    o.random_world_up = a->world_up == "random";
    ContextOptions context_options;
    context_options.device = a->device;
    Context context(context_options);
    const auto summary = synth::generate_bundle(context, o, [](std::size_t t, std::size_t n) {
      stop_if_interrupted();
      if (t % 25 == 0) std::cerr << "copvk synth: frame " << t << "/" << n << "\n";
    });
    std::cout << "wrote " << o.output.string() << ": " << summary.frames << " frames, "
              << summary.segments << " segments (" << summary.timeline << ")";
    if (!summary.sampled_from.empty())
      std::cout << ", timeline shaped like " << summary.sampled_from;
    std::cout << "\n";
  });
}

}  // namespace copvk::cli
