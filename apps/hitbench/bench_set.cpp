#include "hitbench/bench_set.h"

#include "copvk/engine/error.h"
#include "synth/generator.h"

namespace copvk::hitbench {

const std::vector<std::string> kCategories = {"bottle", "bowl", "can",   "cup",     "glass",
                                              "mug",    "pan",  "plate", "saucepan"};

namespace {
constexpr std::uint64_t kSeedRetries = 20;
}

std::vector<BenchHit> generate_bench_set(
    const Context& context, const BenchSetOptions& o,
    const std::function<void(std::size_t, std::size_t)>& on_hit) {
  if (o.hits == 0) fail_input("hitbench: --hits must be at least 1");
  std::vector<BenchHit> out;
  std::uint64_t seed = o.seed;
  for (std::size_t i = 0; i < o.hits; ++i) {
    if (on_hit) on_hit(i, o.hits);
    BenchHit hit;
    hit.category = kCategories[i % kCategories.size()];
    synth::SynthOptions s;
    s.category = hit.category;
    s.noise = o.noise;
    s.frames = o.frames;
    s.image_scale = o.image_scale;
    s.timeline_from = o.timelines;
    s.random_object_frame = o.random_object_frame;
    s.random_world_up = o.random_world_up;
    s.hand_model = o.hand_model;
    s.fingers_off = o.fingers_off;
    if (o.objects) {
      s.object_mesh = *o.objects / (hit.category + ".obj");
      if (!std::filesystem::exists(*s.object_mesh))
        fail_input(s.object_mesh->string() + ": no CAD template for category " + hit.category);
    }
    hit.object = s.object_mesh ? s.object_mesh->string() : "generated";
    for (std::uint64_t attempt = 0;; ++attempt, ++seed) {
      hit.seed = seed;
      hit.name = std::to_string(i) + "_" + hit.category + "_seed" + std::to_string(seed);
      s.seed = seed;
      s.output = o.directory / hit.name;
      try {
        hit.timeline = synth::generate_bundle(context, s, [](std::size_t, std::size_t) {}).timeline;
        break;
      } catch (const Error& e) {
        // The generator refuses seeds that put a grasp out of view; any other error is real.
        if (e.kind() != ErrorKind::InvalidInput || attempt + 1 == kSeedRetries ||
            std::string(e.what()).find("try another seed") == std::string::npos)
          throw;
      }
    }
    ++seed;
    hit.bundle = s.output;
    out.push_back(hit);
  }
  return out;
}

}  // namespace copvk::hitbench
