// The synthetic HIT generator: bundles that validate, ground truth that re-renders to the
// masks, contact sets that behave as each segment type says, determinism, noise, errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>

#include "copvk/engine/silhouette_renderer.h"
#include "copvk/optim/geometry/mesh_distance.h"
#include "hit/bundle.h"
#include "io/image_io.h"
#include "io/npy.h"
#include "io/triangle_mesh.h"
#include "io/umetrack_io.h"
#include "io/webxr_hand_io.h"
#include "shared_data.h"
#include "support/files.h"
#include "support/ground_truth.h"
#include "support/test_context.h"
#include "synth/generator.h"
#include "synth/objects.h"
#include "synth/timeline_plan.h"

namespace {

namespace fs = std::filesystem;
using copvk::hit::SegmentType;

// Half the EPIC resolution unless a test needs the full one: the suite also runs under
// sanitizers, where pixels are slow.
copvk::synth::SynthOptions options(const fs::path& out, int frames, copvk::synth::NoiseLevel noise,
                                   std::uint64_t seed = 3, double scale = 0.5) {
  copvk::synth::SynthOptions o;
  o.output = out;
  o.frames = frames;
  o.noise = noise;
  o.seed = seed;
  o.image_scale = scale;
  return o;
}

void generate(const copvk::synth::SynthOptions& o) {
  copvk::synth::generate_bundle(copvk::test::context(), o, [](std::size_t, std::size_t) {});
}

std::vector<std::uint8_t> mask_of(const fs::path& file) {
  const copvk::io::Image image = copvk::io::read_image(file);
  std::vector<std::uint8_t> m(std::size_t(image.width) * image.height);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = image.pixels[i * image.channels] > 0.5f;
  return m;
}

double set_iou(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.empty() && b.empty()) return 1;
  std::set<std::uint32_t> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  std::size_t common = 0;
  for (auto v : sa) common += sb.count(v);
  return double(common) / double(sa.size() + sb.size() - common);
}

std::array<float, 16> to_float(const copvk::hit::Matrix4& m) {
  std::array<float, 16> out{};
  for (int i = 0; i < 16; ++i) out[i] = float(m[i]);
  return out;
}

copvk::hit::Matrix4 camera_from_object(const copvk::hit::Matrix4& wc,
                                       const copvk::hit::Matrix4& wo) {
  // inverse(wc) * wo for rigid row-major 4x4s.
  copvk::hit::Matrix4 inv{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) inv[4 * r + c] = wc[4 * c + r];
    inv[4 * r + 3] = -(wc[r] * wc[3] + wc[4 + r] * wc[7] + wc[8 + r] * wc[11]);
  }
  inv[15] = 1;
  copvk::hit::Matrix4 out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) out[4 * r + c] += inv[4 * r + k] * wo[4 * k + c];
  return out;
}

std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files[fs::relative(e.path(), dir).string()] = copvk::test::read_file(e.path());
  return files;
}

}  // namespace

TEST_CASE("synth: a noise-free bundle validates and its ground truth re-renders to its masks",
          "[synth][not-sanitized]") {
  copvk::test::TempDir tmp;
  const fs::path dir = tmp / "hit";
  generate(options(dir, 40, copvk::synth::NoiseLevel::None, 3, 1.0));
  const copvk::hit::Bundle b = copvk::hit::load_bundle(dir);
  CHECK(b.warnings.empty());
  REQUIRE(b.frames.size() == 40);
  REQUIRE(b.segments.size() == 5);
  const SegmentType expected[5] = {SegmentType::Static, SegmentType::Unstable, SegmentType::Stable,
                                   SegmentType::Unstable, SegmentType::Static};
  for (int i = 0; i < 5; ++i) REQUIRE(b.segments[i].type == expected[i]);
  REQUIRE(b.ground_truth);
  REQUIRE(b.ground_truth->T_world_from_object.size() == 40);
  REQUIRE(b.ground_truth->hands.size() == 2);

  // The instance mesh at the ground-truth pose, rendered by the soft-silhouette renderer (an
  // independent rasterizer) with so sharp a blur that S > 0.5 is the hard silhouette (at the
  // default blur, stacked faces at an outline dilate it by about a pixel), against the written
  // mask where no hand hides the object.
  const copvk::io::TriangleMesh mesh = copvk::io::load_mesh(dir / "object.obj");
  copvk::RenderSettings settings;
  settings.width = b.camera.width;
  settings.height = b.camera.height;
  settings.sigma_px = 1e-3f;
  copvk::SilhouetteRenderer renderer(copvk::test::context(), mesh.vertices, mesh.faces, settings);
  std::vector<copvk::View> views;
  std::vector<std::size_t> frames;
  for (std::size_t t = 0; t < b.frames.size(); t += 8) {
    copvk::View v;
    v.T_camera_from_object = to_float(camera_from_object(*b.ground_truth->T_world_from_camera[t],
                                                         *b.ground_truth->T_world_from_object[t]));
    v.K = {float(b.camera.fx), float(b.camera.fy), float(b.camera.cx + 0.5),
           float(b.camera.cy + 0.5)};
    views.push_back(v);
    frames.push_back(t);
  }
  const std::vector<float> S = renderer.render(views);
  const std::size_t P = std::size_t(b.camera.width) * b.camera.height;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& fr = b.frames[frames[i]];
    const auto object = mask_of(fr.object_mask);
    std::vector<std::uint8_t> hand(P, 0);
    for (const auto& occluder : fr.occluder_masks) {
      const auto m = mask_of(occluder);
      for (std::size_t p = 0; p < P; ++p) hand[p] |= m[p];
    }
    std::size_t inter = 0, uni = 0;
    for (std::size_t p = 0; p < P; ++p) {
      const bool pred = S[i * P + p] > 0.5f && !hand[p];
      inter += pred && object[p];
      uni += pred || object[p];
    }
    INFO("frame " << frames[i] << ": " << inter << " / " << uni);
    REQUIRE(uni > 500);
    REQUIRE(double(inter) / double(uni) >= 0.99);
  }
}

TEST_CASE("synth: contact sets hold in stable grasps and change in unstable segments", "[synth]") {
  copvk::test::TempDir tmp;
  const fs::path dir = tmp / "hit";
  generate(options(dir, 60, copvk::synth::NoiseLevel::None, 5));
  const copvk::hit::Bundle b = copvk::hit::load_bundle(dir);
  std::size_t stable = 0, unstable = 0;
  for (const auto& s : b.segments) {
    if (s.type == SegmentType::Static) continue;
    const auto& contacts = b.ground_truth->hands.at(*s.hand).contacts;
    REQUIRE(contacts.size() == b.frames.size());
    if (s.type == SegmentType::Stable) {
      ++stable;
      for (std::size_t t = s.first_index; t < s.last_index; ++t) {
        INFO("frames " << t << "-" << t + 1);
        REQUIRE(contacts[t].size() >= 10);
        REQUIRE(set_iou(contacts[t], contacts[t + 1]) >= 0.5);
      }
    } else {
      ++unstable;
      // A pick-up starts without contact and ends holding; a release the other way round.
      INFO("unstable " << s.first << "-" << s.last);
      REQUIRE(set_iou(contacts[s.first_index], contacts[s.last_index]) < 0.5);
    }
  }
  REQUIRE(stable == 1);
  REQUIRE(unstable == 2);
}

TEST_CASE("synth: the same seed gives the same files, another seed does not",
          "[synth][not-sanitized]") {
  copvk::test::TempDir tmp;
  generate(options(tmp / "a", 24, copvk::synth::NoiseLevel::High, 11));
  generate(options(tmp / "b", 24, copvk::synth::NoiseLevel::High, 11));
  generate(options(tmp / "c", 24, copvk::synth::NoiseLevel::High, 12));
  const auto a = tree(tmp / "a"), b = tree(tmp / "b"), c = tree(tmp / "c");
  REQUIRE(a.size() > 100);
  REQUIRE(a == b);
  REQUIRE(a.at("hit.json") != c.at("hit.json"));
}

TEST_CASE("synth: noise moves the estimated hands and masks, not the ground truth",
          "[synth][not-sanitized]") {
  copvk::test::TempDir tmp;
  generate(options(tmp / "clean", 30, copvk::synth::NoiseLevel::None, 7));
  generate(options(tmp / "noisy", 30, copvk::synth::NoiseLevel::Default, 7));
  const auto clean = copvk::hit::load_bundle(tmp / "clean");
  const auto noisy = copvk::hit::load_bundle(tmp / "noisy");
  // Same story: identical ground truth.
  REQUIRE(copvk::test::read_file(tmp / "clean" / "gt_T_world_from_object.npy") ==
          copvk::test::read_file(tmp / "noisy" / "gt_T_world_from_object.npy"));
  for (const std::string side : {"left", "right"}) {
    const auto& est = noisy.hands.at(side);
    const auto& gt = noisy.ground_truth->hands.at(side);
    REQUIRE(gt.vertices == clean.ground_truth->hands.at(side).vertices);
    double error = 0;
    std::size_t n = 0;
    for (std::size_t t = 0; t < noisy.frames.size(); ++t) {
      if (!est.T_camera_from_hand[t]) continue;
      for (std::size_t i = 0; i < est.vertex_count * 3; i += 3, ++n) {
        const std::size_t o = t * est.vertex_count * 3 + i;
        error +=
            std::hypot(est.vertices[o] - gt.vertices[o], est.vertices[o + 1] - gt.vertices[o + 1],
                       est.vertices[o + 2] - gt.vertices[o + 2]);
      }
    }
    REQUIRE(n > 0);
    INFO(side << " mean vertex error " << error / n);
    REQUIRE(error / n > 0.005);
    REQUIRE(error / n < 0.05);
  }
  std::size_t inter = 0, uni = 0, clean_pixels = 0;
  for (std::size_t t = 0; t < clean.frames.size(); ++t) {
    const auto a = mask_of(clean.frames[t].object_mask), b = mask_of(noisy.frames[t].object_mask);
    for (std::size_t p = 0; p < a.size(); ++p) {
      inter += a[p] && b[p];
      uni += a[p] || b[p];
      clean_pixels += a[p];
    }
  }
  REQUIRE(clean_pixels > 1000);
  INFO("mask IoU clean vs noisy " << double(inter) / uni);
  REQUIRE(double(inter) / uni > 0.8);
  REQUIRE(double(inter) / uni < 0.995);
}

TEST_CASE("synth: a mismatched instance is the ground truth mesh, the template the input",
          "[synth]") {
  copvk::test::TempDir tmp;
  auto o = options(tmp / "hit", 30, copvk::synth::NoiseLevel::High, 2);
  o.instance_mismatch = true;
  o.category = "bottle";
  generate(o);
  const auto b = copvk::hit::load_bundle(tmp / "hit");
  REQUIRE(b.object.category == "bottle");
  REQUIRE(b.ground_truth->object_mesh);
  const auto templ = copvk::io::load_mesh(b.object.mesh);
  const auto instance = copvk::io::load_mesh(*b.ground_truth->object_mesh);
  REQUIRE(templ.faces == instance.faces);
  REQUIRE(templ.vertices != instance.vertices);
}

TEST_CASE("synth: bad options and an occupied output are clear errors", "[synth]") {
  copvk::test::TempDir tmp;
  const std::string occupied = copvk::test::error_message([&] {
    tmp.write("full/file.txt", "x");
    generate(options(tmp / "full", 30, copvk::synth::NoiseLevel::None));
  });
  REQUIRE_THAT(occupied, Catch::Contains("exists and is not an empty directory"));
  auto o = options(tmp / "x", 30, copvk::synth::NoiseLevel::None);
  o.category = "teapot";
  REQUIRE_THAT(copvk::test::error_message([&] { generate(o); }),
               Catch::Contains("no generated object for category \"teapot\""));
  o.category = "mug";
  o.timeline = "static:10,wobbly:5";
  REQUIRE_THAT(copvk::test::error_message([&] { generate(o); }),
               Catch::Contains("\"wobbly:5\": expected static, unstable or stable"));
  o.timeline = "static:10,stable";
  REQUIRE_THAT(copvk::test::error_message([&] { generate(o); }),
               Catch::Contains("give a length for every segment or for none"));
  for (const auto& e : fs::directory_iterator(tmp.path()))
    REQUIRE(e.path().filename().string().find(".partial-") == std::string::npos);
  REQUIRE_FALSE(fs::exists(tmp / "x"));
}

TEST_CASE("synth: timelines are made consistent and keep their frame count", "[synth]") {
  using copvk::synth::Transition;
  auto plan = copvk::synth::parse_timeline_spec("static:10,stable:20,static:10", 0);
  REQUIRE(copvk::synth::timeline_frames(plan) == 38);
  plan = copvk::synth::make_consistent(plan);
  REQUIRE(plan.size() == 5);
  REQUIRE(plan[1].transition == Transition::PickUp);
  REQUIRE(plan[3].transition == Transition::Release);
  auto nudge = copvk::synth::make_consistent(
      copvk::synth::parse_timeline_spec("static,unstable,static", 61));
  REQUIRE(copvk::synth::timeline_frames(nudge) == 61);
  REQUIRE(nudge[1].transition == Transition::Nudge);
  REQUIRE(copvk::synth::timeline_frames(copvk::synth::default_timeline(150)) == 150);
}

TEST_CASE("synth: generated objects are closed, outward and the right size", "[synth]") {
  for (const auto& category : copvk::synth::generated_categories()) {
    INFO(category);
    const auto mesh = copvk::synth::generated_object(category);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double volume = 0;
    for (std::size_t f = 0; f < mesh.faces.size(); f += 3) {
      for (int k = 0; k < 3; ++k) ++edges[{mesh.faces[f + k], mesh.faces[f + (k + 1) % 3]}];
      const float* a = &mesh.vertices[3 * mesh.faces[f]];
      const float* b = &mesh.vertices[3 * mesh.faces[f + 1]];
      const float* c = &mesh.vertices[3 * mesh.faces[f + 2]];
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6.0;
    }
    for (const auto& [e, n] : edges) {
      REQUIRE(n == 1);                                 // each directed edge once ...
      REQUIRE(edges.count({e.second, e.first}) == 1);  // ... and its opposite once: closed
    }
    REQUIRE(volume > 1e-5);  // outward (> 10 cm^3)
    float z_lo = 1e9f, z_hi = -1e9f;
    for (std::size_t i = 2; i < mesh.vertices.size(); i += 3) {
      z_lo = std::min(z_lo, mesh.vertices[i]);
      z_hi = std::max(z_hi, mesh.vertices[i]);
    }
    REQUIRE(z_lo == Approx(0).margin(1e-6));
    REQUIRE(z_hi > 0.015f);
    REQUIRE(z_hi < 0.3f);
  }
}

TEST_CASE("synth: timelines sampled from the published files", "[data][synth][not-sanitized]") {
  if (!shared_data_available()) return;
  copvk::test::TempDir tmp;
  auto o = options(tmp / "hit", 60, copvk::synth::NoiseLevel::Low, 21);
  o.timeline_from = "../shared/data/timelines/epic_hit.json";
  REQUIRE(fs::exists(*o.timeline_from));
  const auto summary =
      copvk::synth::generate_bundle(copvk::test::context(), o, [](std::size_t, std::size_t) {});
  REQUIRE_FALSE(summary.sampled_from.empty());
  const auto b = copvk::hit::load_bundle(tmp / "hit");
  REQUIRE(b.frames.size() >= 60);
}

// Each fingertip region's distance to the object in the first frame of a one-grasp bundle
// (that frame holds the grasp as planned; later ones move the fingers a little).
std::vector<double> first_frame_fingertip_gaps(const copvk::hit::Bundle& b) {
  REQUIRE(b.segments.size() == 1);
  const copvk::io::TriangleMesh mesh = copvk::io::load_mesh(b.object.mesh);
  std::vector<double> vertices(mesh.vertices.begin(), mesh.vertices.end());
  for (double& x : vertices) x *= b.object.metres_per_unit;
  const copvk::MeshDistance surface(vertices, mesh.faces);
  const std::string& side = *b.segments[0].hand;
  const auto& hand = b.ground_truth->hands.at(side);
  const auto& topology = b.hands.at(side).topology;
  const Eigen::Isometry3d object_from_camera = copvk::test::truth_in_camera(b, 0).inverse();
  std::vector<double> gaps;
  for (std::uint32_t r = 0; r < topology.fingertip_regions; ++r) {
    double gap = 1;
    for (std::uint32_t v : topology.contact_regions[r]) {
      const float* p = &hand.vertices[3 * v];
      gap = std::min(
          gap, surface.unsigned_distance(object_from_camera * Eigen::Vector3d(p[0], p[1], p[2])));
    }
    gaps.push_back(gap);
  }
  return gaps;
}

copvk::synth::SynthOptions cup_grasp(const fs::path& out, std::uint64_t seed) {
  auto o = options(out, 30, copvk::synth::NoiseLevel::Low, seed);
  o.object_mesh = "../shared/data/objects/epic/cup.obj";
  o.category = "cup";
  o.timeline = "stable:30";
  return o;
}

TEST_CASE("synth: every fingertip of the EPIC cup's generated grasps touches it",
          "[data][synth][not-sanitized]") {
  if (!shared_data_available()) return;
  // Seeds whose grasp at the one best-facing site closed fingers in the air beside the handle:
  // the index and little finger 1.1 and 2.0 cm off (2031), the thumb 3.8-3.9 cm (2032, 1012).
  for (std::uint64_t seed : {2031, 2032, 1012}) {
    INFO("seed " << seed);
    copvk::test::TempDir tmp;
    generate(cup_grasp(tmp / "hit", seed));
    const auto gaps = first_frame_fingertip_gaps(copvk::hit::load_bundle(tmp / "hit"));
    for (std::size_t r = 0; r < gaps.size(); ++r) {
      INFO("fingertip region " << r);
      CHECK(gaps[r] < 0.003);
    }
  }
}

TEST_CASE("synth: UmeTrack's hand grasps too, and leaves fingers off the object when asked",
          "[data][synth][not-sanitized]") {
  if (!shared_data_available()) return;
  const copvk::UmeTrackModel umetrack =
      copvk::io::load_umetrack_model(kSharedData / "hands/umetrack/generic_hand_model.json");
  // At some sites the object settles against the open fingers and no finger can be left off
  // (seeds 2032 and 2033: 0.4-1.5 mm); these two grasps leave them 18-27 mm off.
  for (std::uint64_t seed : {2031, 2034}) {
    for (const double off : {0.0, 1.0}) {
      INFO("seed " << seed << ", fingers off " << off);
      copvk::test::TempDir tmp;
      auto o = cup_grasp(tmp / "hit", seed);
      o.hand_model = umetrack;
      o.fingers_off = off;
      generate(o);
      const copvk::hit::Bundle b = copvk::hit::load_bundle(tmp / "hit");
      CHECK(b.hands.at(*b.segments[0].hand).vertex_count == umetrack.vertex_count());
      const auto gaps = first_frame_fingertip_gaps(b);
      for (std::size_t r = 0; r < gaps.size(); ++r) {
        INFO("fingertip region " << r << ": " << gaps[r] * 1e3 << " mm off");
        if (off > 0 && r >= 2)
          CHECK(gaps[r] > 0.01);
        else
          CHECK(gaps[r] < 0.003);
      }
    }
  }
}

TEST_CASE("synth: the WebXR hand grasps as well", "[data][synth][not-sanitized]") {
  if (!shared_data_available()) return;
  const copvk::WebXrHandModel webxr =
      copvk::io::load_webxr_hand(kSharedData / "hands/webxr-generic-hand/right.glb");
  for (std::uint64_t seed : {2031, 2034}) {
    INFO("seed " << seed);
    copvk::test::TempDir tmp;
    auto o = cup_grasp(tmp / "hit", seed);
    o.hand_model = webxr;
    generate(o);
    const copvk::hit::Bundle b = copvk::hit::load_bundle(tmp / "hit");
    CHECK(b.hands.at(*b.segments[0].hand).vertex_count == webxr.vertex_count());
    const auto gaps = first_frame_fingertip_gaps(b);
    for (std::size_t r = 0; r < gaps.size(); ++r) {
      INFO("fingertip region " << r << ": " << gaps[r] * 1e3 << " mm off");
      CHECK(gaps[r] < 0.003);
    }
  }
}
