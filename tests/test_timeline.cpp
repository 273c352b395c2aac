// COP's in-memory input: a timeline built in memory, masks handed over by a callback, the
// checks that name what a caller got wrong, and a bundle's timeline equal to its in-memory copy.
#include <catch2/catch.hpp>

#include <cmath>

#include "cop/eigen_pose.h"
#include "copvk/cop/cop_run.h"
#include "copvk/engine/depth_rasterizer.h"
#include "copvk/engine/error.h"
#include "copvk/optim/metrics/pose_metrics.h"
#include "hit/bundle.h"
#include "hit/timeline.h"
#include "io/triangle_mesh.h"
#include "support/files.h"
#include "support/test_context.h"
#include "synth/generator.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

constexpr int kWidth = 160, kHeight = 120;

// Cameras 0.45 m from the origin, 40 degrees above the table, around it in steps of 25 degrees,
// looking at a point 4 cm above the origin.
Eigen::Isometry3d world_from_camera(int i) {
  const double around = 0.44 * i, up = 0.7;
  const Eigen::Vector3d target(0, 0, 0.04);
  const Eigen::Vector3d centre =
      target + 0.45 * Eigen::Vector3d(std::cos(around) * std::cos(up),
                                      std::sin(around) * std::cos(up), std::sin(up));
  Eigen::Matrix3d R;  // x right, y down, z forward
  R.col(2) = (target - centre).normalized();
  R.col(0) = R.col(2).cross(Eigen::Vector3d::UnitZ()).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.linear() = R;
  W.translation() = centre;
  return W;
}

// The mug resting on the table, turned about the world's z, with its masks rendered for each
// frame: a static segment of `frames` frames that touches no file once built.
struct RestingMug {
  cop::Timeline timeline;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  std::vector<cop::FrameMasks> masks;
  std::size_t mask_calls = 0;
};

std::unique_ptr<RestingMug> resting_mug(std::size_t frames) {
  auto mug = std::make_unique<RestingMug>();
  const io::TriangleMesh mesh = io::load_mesh("assets/sample_mug.obj");
  cop::Timeline& t = mug->timeline;
  t.name = "in-memory mug";
  t.object.category = "mug";
  t.object.vertices = mesh.vertices;
  t.object.faces = mesh.faces;
  t.object.is_instance = true;
  mug->world_from_object.linear() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  mug->world_from_object.translation() = Eigen::Vector3d(0.01, -0.02, 0);
  DepthRasterizer raster(test::context(), kWidth, kHeight);
  const cop::Camera camera{kWidth, kHeight, 200, 200, 79.5, 59.5};
  for (std::size_t i = 0; i < frames; ++i) {
    const Eigen::Isometry3d W = world_from_camera(int(i));
    t.frames.push_back({std::int64_t(10 * i), cop::matrix4(W), camera, true});
    const Eigen::Isometry3d camera_from_object = W.inverse() * mug->world_from_object;
    std::vector<float> in_camera;
    for (std::size_t v = 0; v < mesh.vertices.size(); v += 3) {
      const Eigen::Vector3d p =
          camera_from_object *
          Eigen::Vector3d(mesh.vertices[v], mesh.vertices[v + 1], mesh.vertices[v + 2]);
      for (int k = 0; k < 3; ++k) in_camera.push_back(float(p[k]));
    }
    // The rasterizer samples pixel centres at +0.5, OpenCV at integers.
    const DepthImage depth = raster.render(
        in_camera, mesh.faces,
        {float(camera.fx), float(camera.fy), float(camera.cx + 0.5), float(camera.cy + 0.5)});
    cop::FrameMasks m;
    for (std::uint32_t f : depth.face) m.object.push_back(f != DepthImage::kNoFace);
    mug->masks.push_back(std::move(m));
  }
  t.segments.push_back(
      {cop::SegmentType::Static, 0, t.frames.back().number, std::nullopt, 0, frames - 1});
  RestingMug* m = mug.get();
  t.masks = [m](std::size_t i) {
    ++m->mask_calls;
    return m->masks.at(i);
  };
  return mug;
}

}  // namespace

TEST_CASE("COP finds a resting object in a timeline built in memory", "[cop]") {
  auto mug = resting_mug(4);
  cop::CopSettings settings;
  settings.iterations = 60;
  settings.frames = 4;
  settings.render_size = 96;
  const cop::CopResult r = cop::run_cop(test::context(), mug->timeline, settings);
  CHECK(mug->mask_calls >= 4);
  CHECK_FALSE(r.scale_optimised);  // is_instance
  const auto poses = cop::complete_poses(mug->timeline, cop::pose_samples(r));
  REQUIRE(poses.size() == 4);
  const auto& v = mug->timeline.object.vertices;
  double add = 0;
  for (const auto& p : poses) {
    const Eigen::Isometry3d found = cop::isometry(p.T_world_from_object);
    double sum = 0;
    for (std::size_t i = 0; i < v.size(); i += 3) {
      const Eigen::Vector3d x(v[i], v[i + 1], v[i + 2]);
      sum += (found * x - mug->world_from_object * x).norm();
    }
    add += sum / double(v.size() / 3) / double(poses.size());
  }
  INFO("ADD " << add << " m");
  CHECK(add < 0.1 * 0.13);  // ADD@10 % of the mug's diameter, about 13 cm
}

TEST_CASE("COP names what is wrong with a timeline built in memory", "[cop]") {
  auto mug = resting_mug(2);
  const cop::CopSettings settings;
  const auto fails_with = [&](const cop::Timeline& t, const std::string& what) {
    CHECK_THROWS_MATCHES(cop::run_cop(test::context(), t, settings), Error,
                         Catch::Predicate<Error>(
                             [&](const Error& e) {
                               return e.kind() == ErrorKind::InvalidInput &&
                                      std::string(e.what()).find("timeline in-memory mug: " +
                                                                 what) != std::string::npos;
                             },
                             what));
  };
  cop::Timeline t = mug->timeline;
  t.masks = nullptr;
  fails_with(t, "masks: expected a function");

  t = mug->timeline;
  t.object.faces.push_back(0);
  fails_with(t, "object.faces: expected F x 3");

  t = mug->timeline;
  t.segments[0].last_index = 7;
  fails_with(t, "segments[0]: expected first_index <= last_index");

  t = mug->timeline;
  t.segments[0].type = cop::SegmentType::Stable;
  fails_with(t, "segments[0].hand: expected a hand");

  t = mug->timeline;
  t.frames[1].T_world_from_camera.reset();
  fails_with(t, "frames[1].T_world_from_camera: expected a camera pose");

  t = mug->timeline;
  cop::HandTrack hand;
  hand.vertex_count = 3;
  hand.vertices.assign(3 * 3, 0.0f);  // one frame's worth for a two-frame timeline
  hand.T_camera_from_hand.resize(2);
  hand.topology.contact_regions = {{0}, {1}};
  hand.topology.fingertip_regions = 1;
  t.hands["right"] = hand;
  fails_with(t, "hands.right.vertices: expected frames x vertex_count x 3 = 18 floats, got 9");

  t = mug->timeline;
  t.masks = [](std::size_t) { return cop::FrameMasks{std::vector<std::uint8_t>(10, 1), {}}; };
  fails_with(t, "frame 0 masks: expected an object mask of 160 x 120 bytes, got 10");
}

TEST_CASE("COP gives the same poses, to the bit, from a bundle and from its masks in memory",
          "[cop]") {
  test::TempDir tmp;
  synth::SynthOptions o;
  o.output = tmp / "hit";
  o.seed = 6;
  o.timeline = "static:6,unstable:6,stable:8";
  o.frames = 18;
  o.image_scale = 0.5;
  synth::generate_bundle(test::context(), o, [](std::size_t, std::size_t) {});
  const hit::Bundle bundle = hit::load_bundle(tmp / "hit");
  const cop::Timeline from_files = hit::timeline(bundle);
  // The same timeline with every frame's masks read once, up front, and handed over from memory.
  cop::Timeline in_memory = from_files;
  auto masks = std::make_shared<std::vector<cop::FrameMasks>>();
  for (std::size_t i = 0; i < bundle.frames.size(); ++i)
    masks->push_back(hit::read_frame_masks(bundle, i));
  in_memory.masks = [masks](std::size_t i) { return masks->at(i); };

  cop::CopSettings settings;
  settings.iterations = 12;
  settings.frames = 4;
  settings.render_size = 64;
  const auto poses_of = [&](const cop::Timeline& t) {
    return cop::complete_poses(t, cop::pose_samples(cop::run_cop(test::context(), t, settings)));
  };
  const auto a = poses_of(from_files), b = poses_of(in_memory);
  REQUIRE(a.size() == bundle.frames.size());
  REQUIRE(b.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].T_camera_from_object == b[i].T_camera_from_object);
    CHECK(a[i].scale == b[i].scale);
  }
}
