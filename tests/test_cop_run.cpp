// COP along a timeline: propagation between segment frames and whole runs on generated bundles
// (test_cop_choices.cpp has what needs no optimisation).
#include <catch2/catch.hpp>

#include <functional>
#include <numbers>

#include "cop/eigen_pose.h"
#include "copvk/cop/cop_run.h"
#include "copvk/cop/initialisations.h"
#include "copvk/cop/segment_input.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/geometry/row_major.h"
#include "eval/run_metrics.h"
#include "hit/timeline.h"
#include "hitbench/bench_report.h"
#include "io/triangle_mesh.h"
#include "outputs/run_outputs.h"
#include "results/poses_file.h"
#include "support/files.h"
#include "support/ground_truth.h"
#include "support/test_context.h"
#include "synth/generator.h"

using namespace copvk;
using hit::SegmentType;
using test::truth_in_camera;

namespace {

// `adjust` changes the generator's options before it runs.
hit::Bundle generated(const test::TempDir& tmp, const std::string& timeline, std::uint64_t seed,
                      const std::function<void(synth::SynthOptions&)>& adjust = {}) {
  synth::SynthOptions o;
  o.output = tmp / "hit";
  o.seed = seed;
  o.timeline = timeline;
  o.frames = 24;
  o.noise = synth::NoiseLevel::None;
  o.image_scale = 0.5;
  if (adjust) adjust(o);
  synth::generate_bundle(test::context(), o, [](std::size_t, std::size_t) {});
  return hit::load_bundle(tmp / "hit");
}

// Enough to find a resting object to ADD@10 %.
cop::CopSettings resting_object_settings() {
  cop::CopSettings s;
  s.iterations = 60;
  s.frames = 4;
  s.render_size = 96;
  return s;
}

// A few steps on a few small frames: enough to see which terms and layouts a segment uses.
cop::CopSettings few_steps() {
  cop::CopSettings settings;
  settings.iterations = 4;
  settings.frames = 3;
  settings.render_size = 48;
  return settings;
}

}  // namespace

TEST_CASE("COP propagates a pose between segment frames exactly", "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:8,unstable:16,stable:10", 3);
  const cop::Timeline t = hit::timeline(b);
  REQUIRE(b.segments.size() == 3);  // static, the pick-up, the grasp
  REQUIRE(b.segments[1].type == SegmentType::Unstable);
  const auto from_in = cop::segment_input(t, b.segments[0], 6, 64);
  const auto to_in = cop::segment_input(t, b.segments[1], 30, 64);
  // The true poses in the static segment's frame (world), as if solved perfectly.
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t t = 0; t < from_in.frames.size(); ++t)
    poses.push_back(from_in.camera_from_frame[t].inverse() * truth_in_camera(b, from_in.frames[t]));
  const SegmentStart s = cop::propagated_start(t, 0, from_in, poses, 1.3, 1, to_in);
  CHECK(s.scale == 1.3);
  CHECK(s.source == "propagated from segment 0 (static), at rest");
  // The pick-up's first sampled frame, while the object still rests where the static segment
  // left it: the propagated pose is the true T_hand_from_object there.
  const std::size_t f = from_in.frames.back(), g = to_in.frames.front();
  const auto world_from_object = [&](std::size_t i) {
    return cop::isometry(*b.ground_truth->T_world_from_object[i]);
  };
  REQUIRE(world_from_object(f).isApprox(world_from_object(g), 1e-9));
  const Eigen::Isometry3d expected = to_in.camera_from_frame[0].inverse() * truth_in_camera(b, g);
  CHECK(s.T_frame_from_object.isApprox(expected, 1e-6));
  // Every frame of the pick-up starts with the object where the static segment has it: the
  // truth until the lift, while the hand moves about it.
  REQUIRE(s.per_frame.size() == to_in.frames.size());
  std::size_t resting = 0, hand_moved = 0;
  for (std::size_t t = 0; t < to_in.frames.size(); ++t) {
    const std::size_t h = to_in.frames[t];
    const Eigen::Isometry3d in_world = cop::isometry(*b.frames[h].T_world_from_camera) *
                                       to_in.camera_from_frame[t] * s.per_frame[t];
    CHECK(in_world.isApprox(world_from_object(f), 1e-6));
    if (!world_from_object(h).isApprox(world_from_object(f), 1e-9)) continue;
    ++resting;
    CHECK(s.per_frame[t].isApprox(to_in.camera_from_frame[t].inverse() * truth_in_camera(b, h),
                                  1e-6));
    const double apart =
        (s.per_frame[t].translation() - s.T_frame_from_object.translation()).norm();
    if (apart > 1e-4) ++hand_moved;  // where keeping T_hand_from_object would be wrong
  }
  INFO(resting << " of " << to_in.frames.size() << " pick-up frames resting, " << hand_moved
               << " with the hand moved");
  CHECK(resting >= 2);
  CHECK(hand_moved >= 1);
  // The released code's way: every frame from the transition frame's T_hand_from_object.
  const SegmentStart with_hand = cop::propagated_start(t, 0, from_in, poses, 1.3, 1, to_in, false);
  CHECK(with_hand.source == "propagated from segment 0 (static)");
  CHECK(with_hand.per_frame.empty());
  CHECK(with_hand.T_frame_from_object.isApprox(s.T_frame_from_object, 1e-12));

  // From the grasp back into the pick-up the object moves with the hand: one pose for all.
  const auto grasp_in = cop::segment_input(t, b.segments[2], 6, 64);
  std::vector<Eigen::Isometry3d> grasp_poses;
  for (std::size_t t = 0; t < grasp_in.frames.size(); ++t)
    grasp_poses.push_back(grasp_in.camera_from_frame[t].inverse() *
                          truth_in_camera(b, grasp_in.frames[t]));
  const SegmentStart back = cop::propagated_start(t, 2, grasp_in, grasp_poses, 1, 1, to_in);
  CHECK(back.source == "propagated from segment 2 (stable)");
  CHECK(back.per_frame.empty());
  const std::size_t last = to_in.frames.size() - 1;
  CHECK(back.T_frame_from_object.isApprox(
      to_in.camera_from_frame[last].inverse() * truth_in_camera(b, to_in.frames[last]), 1e-6));
}

TEST_CASE("COP finds a resting object, and its outputs cover every frame", "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:12", 5);
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings = resting_object_settings();
  settings.coarse_render_size = 0;  // every step at the full render size
  std::size_t steps = 0;
  const cop::CopResult r =
      cop::run_cop(test::context(), t, settings, [&](const cop::CopProgress&) { ++steps; });
  CHECK(steps == 60);
  CHECK_FALSE(r.scale_optimised);  // ground truth without a separate instance mesh
  REQUIRE(r.segments.size() == 1);
  // The yaws on each resting face; nothing to propagate from.
  REQUIRE(!r.resting.empty());
  CHECK(r.segments[0].starts.size() == r.resting.size() * settings.static_yaws);
  const auto poses = cop::complete_poses(t, cop::pose_samples(r));
  REQUIRE(poses.size() == b.frames.size());
  const eval::RunMetrics m = eval::evaluate_run(test::context(), b, poses);
  INFO("ADD " << *m.segments[0].add_m << " m of a " << m.diameter_m << " m object, IoU "
              << *m.segments[0].iou);
  CHECK((*m.segments[0].add_success)[2]);
  CHECK(*m.segments[0].iou > 0.85);
  const auto reports = outputs::segment_reports(b, r);
  CHECK(reports[0].frames_used.size() == 4);
  CHECK(reports[0].initialisations[reports[0].chosen].iou ==
        Approx(r.segments[0].starts[r.segments[0].chosen].iou));
  CHECK_THAT(reports[0].reason, Catch::Contains("highest mean IoU"));
  // Each initialisation's distance from the truth, measured as eval measures ADD: the chosen
  // one within ADD@10 % and never nearer than the nearest one.
  double nearest = 1e9;
  for (const auto& i : reports[0].initialisations) {
    REQUIRE(i.ground_truth_add_m);
    CHECK(*i.ground_truth_add_m >= 0);
    nearest = std::min(nearest, *i.ground_truth_add_m);
  }
  const double chosen_add = *reports[0].initialisations[reports[0].chosen].ground_truth_add_m;
  CHECK(chosen_add < 0.1 * m.diameter_m);
  CHECK(chosen_add >= nearest);
  const auto choices = hitbench::segment_choices(b.segments, reports, m.diameter_m);
  REQUIRE(choices.size() == 1);
  CHECK(choices[0].type == hit::SegmentType::Static);
  CHECK(choices[0].chosen_success);
  CHECK(choices[0].best_success);
  // A failure of the choice: the same reports with every initialisation but the chosen one
  // moved within the threshold and the chosen one beyond it.
  auto missed = reports;
  for (auto& i : missed[0].initialisations) i.ground_truth_add_m = 0.05 * m.diameter_m;
  missed[0].initialisations[missed[0].chosen].ground_truth_add_m = 0.2 * m.diameter_m;
  const auto missed_choice = hitbench::segment_choices(b.segments, missed, m.diameter_m);
  REQUIRE(missed_choice.size() == 1);
  CHECK_FALSE(missed_choice[0].chosen_success);
  CHECK(missed_choice[0].best_success);
  // Without ground-truth poses there is nothing to measure, and no choice to judge.
  hit::Bundle without_truth = b;
  without_truth.ground_truth.reset();
  const auto unmeasured = outputs::segment_reports(without_truth, r);
  for (const auto& i : unmeasured[0].initialisations) CHECK_FALSE(i.ground_truth_add_m);
  CHECK(hitbench::segment_choices(b.segments, unmeasured, m.diameter_m).empty());
}

TEST_CASE("COP weighs the physical terms of unstable segments on their own where asked", "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:8,unstable:8,stable:8", 3);
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings = few_steps();
  const auto physical = [&](const cop::CopResult& r, SegmentType type) {
    double sum = 0;
    for (std::size_t i = 0; i < b.segments.size(); ++i)
      if (b.segments[i].type == type)
        for (const SolvedStart& st : r.segments[i].starts) sum += st.push + st.pull;
    return sum;
  };
  REQUIRE(settings.lambda_phys_unstable == 0.0f);  // the default: off in unstable segments
  const cop::CopResult apart = cop::run_cop(test::context(), t, settings);
  settings.lambda_phys_unstable.reset();  // the paper's (docs/method.md): lambda_phys there too
  const cop::CopResult same = cop::run_cop(test::context(), t, settings);
  CHECK(physical(same, SegmentType::Unstable) > 0);
  CHECK(physical(apart, SegmentType::Unstable) == 0);
  CHECK(physical(apart, SegmentType::Stable) > 0);
  for (const SolvedStart& st : apart.segments[1].starts)
    CHECK(st.total == Approx(st.mask + st.stable_grasp + st.push + st.pull));
}

TEST_CASE("COP leaves fingertips far off the object unpulled in stable grasps", "[cop]") {
  test::TempDir tmp;
  // Middle, ring and little fingers held off the object.
  const hit::Bundle b = generated(tmp, "static:8,unstable:8,stable:8", 3,
                                  [](synth::SynthOptions& o) { o.fingers_off = 1; });
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings = few_steps();
  REQUIRE(settings.pull_reach_stable == 0.01);  // the default
  const auto pull = [&](const cop::CopResult& r, SegmentType type) {
    double sum = 0;
    for (std::size_t i = 0; i < b.segments.size(); ++i)
      if (b.segments[i].type == type)
        for (const SolvedStart& st : r.segments[i].starts) sum += st.pull;
    return sum;
  };
  settings.pull_reach_stable = 0;  // the paper's E_pull (docs/method.md, "Energies")
  const cop::CopResult all = cop::run_cop(test::context(), t, settings);
  settings.pull_reach_stable = 0.001;
  const cop::CopResult near = cop::run_cop(test::context(), t, settings);
  REQUIRE(pull(all, SegmentType::Stable) > 0);
  CHECK(pull(near, SegmentType::Stable) < 0.5 * pull(all, SegmentType::Stable));
  CHECK(pull(near, SegmentType::Unstable) == pull(all, SegmentType::Unstable));
}

TEST_CASE("COP corrects the estimated hand in stable grasps, the paper's layout one setting away",
          "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:8,unstable:8,stable:8", 3);
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings = few_steps();
  REQUIRE(settings.correct_hand);  // the default
  for (const bool correct : {true, false}) {
    INFO("correct_hand " << correct);
    settings.correct_hand = correct;
    const cop::CopResult r = cop::run_cop(test::context(), t, settings);
    for (std::size_t i = 0; i < b.segments.size(); ++i) {
      const bool stable = b.segments[i].type == SegmentType::Stable;
      for (const SolvedStart& st : r.segments[i].starts) {
        CHECK(st.hand_corrections.size() == (stable && correct ? st.poses.size() : 0));
        CHECK(st.total == Approx(st.mask + st.stable_grasp + st.push + st.pull + st.hand_prior));
        if (!(stable && correct)) CHECK(st.hand_prior == 0);
      }
    }
  }
}

TEST_CASE("HOMan: per-frame poses in every segment, smoothness instead of E_SG, no propagation",
          "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:8,unstable:8,stable:8", 3);
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings;
  settings.method = cop::Method::Homan;
  settings.iterations = 6;
  settings.frames = 3;
  settings.render_size = 48;
  const cop::CopResult r = cop::run_cop(test::context(), t, settings);
  CHECK(r.visits == std::vector<std::size_t>{0, 1, 2});
  for (const cop::SolvedSegment& s : r.segments) {
    CHECK(s.visits == 1);
    for (const SolvedStart& st : s.starts) {
      CHECK_THAT(st.source, !Catch::Contains("propagated"));
      CHECK(st.stable_grasp == 0);
      CHECK(st.smoothness > 0);
      CHECK(st.total == Approx(st.mask + st.push + st.pull + st.smoothness));
    }
  }
  // The static segment too has a pose per frame, which drift apart as they are fitted alone.
  const SolvedStart& rest = r.segments[0].starts[r.segments[0].chosen];
  REQUIRE(rest.poses.size() == 3);
  CHECK_FALSE(rest.poses[0].isApprox(rest.poses[2], 1e-9));
}

TEST_CASE("COP coarse to fine: geometry weighs the same at half the render size once scaled",
          "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "stable:10", 4);
  const cop::Timeline timeline = hit::timeline(b);
  const hit::Segment& seg = b.segments[0];
  const cop::SegmentInput fine = cop::segment_input(timeline, seg, 4, 96);
  const cop::SegmentInput coarse = cop::segment_input(timeline, seg, 4, 48);
  REQUIRE(fine.frames == coarse.frames);
  const io::TriangleMesh mesh = io::load_mesh(b.object.mesh);
  ObjectMesh object{mesh.vertices, mesh.faces, angle_weighted_normals(mesh.vertices, mesh.faces)};
  SegmentEnergies at_fine(test::context(), object, {96, 96});
  SegmentEnergies at_coarse(test::context(), object, {48, 48});
  at_fine.set_segment(fine.energies);
  at_coarse.set_segment(coarse.energies);
  std::vector<std::array<float, 16>> poses;
  for (std::size_t t = 0; t < fine.frames.size(); ++t)
    poses.push_back(
        row_major(fine.camera_from_frame[t].inverse() * truth_in_camera(b, fine.frames[t]) *
                  Eigen::Translation3d(0.004 * double(t), 0.01, 0)));
  const std::vector<float> scales{1.0f};
  SegmentWeights w;
  const SegmentEvaluation f = at_fine.evaluate(poses, scales, w);
  w.geometry.stable_grasp_weight = w.geometry.physical_weight = 2;  // R / R_c
  const SegmentEvaluation c = at_coarse.evaluate(poses, scales, w);
  REQUIRE(f.stable_grasp[0] > 0);
  REQUIRE(f.pull[0] > 0);
  CHECK(c.stable_grasp[0] == Approx(f.stable_grasp[0]).epsilon(1e-4));
  CHECK(c.push[0] == Approx(f.push[0]).epsilon(1e-4).margin(1e-9));
  CHECK(c.pull[0] == Approx(f.pull[0]).epsilon(1e-4));
}

TEST_CASE("COP finds a resting object whatever the mesh's frame and the world's up", "[cop]") {
  // The same generated timeline with the mesh written in a random frame, then also the world
  // turned at random (world.up says where up went): the resting-face starts find it as well.
  for (const bool world : {false, true}) {
    INFO("random world up " << world);
    test::TempDir tmp;
    const hit::Bundle b = generated(tmp, "static:12", 5, [&](synth::SynthOptions& o) {
      o.random_object_frame = true;
      o.random_world_up = world;
    });
    const cop::Timeline t = hit::timeline(b);
    REQUIRE(b.world_up);
    CHECK((std::abs((*b.world_up)[2] - 1) > 1e-3) == world);
    cop::CopSettings settings = resting_object_settings();
    settings.frames = 8;  // four 96-pixel frames leave a mug's up and down to chance
    settings.render_size = 128;
    settings.iterations = 100;
    const cop::CopResult r = cop::run_cop(test::context(), t, settings);
    const auto poses = cop::complete_poses(t, cop::pose_samples(r));
    const eval::RunMetrics m = eval::evaluate_run(test::context(), b, poses);
    INFO("ADD " << *m.segments[0].add_m << " m of a " << m.diameter_m << " m object");
    CHECK((*m.segments[0].add_success)[2]);
  }
}

TEST_CASE("COP reconstructs a whole timeline alike whatever the mesh's frame and the world's up",
          "[cop]") {
  // One generated rest, pick-up and grasp, written as given and again with the mesh in a random
  // frame and the world turned (the truth with them); no priors, so the stable grasp starts from
  // rotations spread over SO(3). Every segment is found both ways, to about the same ADD.
  std::vector<double> add[2];
  double threshold = 0;
  for (const bool turned : {false, true}) {
    INFO("mesh frame and world up random: " << turned);
    test::TempDir tmp;
    const hit::Bundle b =
        generated(tmp, "static:8,unstable:8,stable:16", 5, [&](synth::SynthOptions& o) {
          o.frames = 32;
          o.random_object_frame = o.random_world_up = turned;
        });
    REQUIRE(b.segments.size() == 3);
    const cop::Timeline t = hit::timeline(b);
    cop::CopSettings settings;
    settings.frames = 8;
    settings.render_size = 128;
    settings.iterations = 100;
    REQUIRE(settings.priors == nullptr);
    const cop::CopResult r = cop::run_cop(test::context(), t, settings);
    const auto poses = cop::complete_poses(t, cop::pose_samples(r));
    const eval::RunMetrics m = eval::evaluate_run(test::context(), b, poses);
    threshold = 0.1 * m.diameter_m;
    for (const auto& segment : m.segments) {
      INFO("segment ADD " << *segment.add_m << " m of a " << m.diameter_m << " m object");
      CHECK((*segment.add_success)[2]);
      add[turned].push_back(*segment.add_m);
    }
  }
  // Measured: 0.16, 0.29, 0.89 cm as given; 0.19, 0.22, 0.74 cm turned (a 12.9 cm mug).
  for (std::size_t s = 0; s < add[0].size(); ++s) {
    INFO("segment " << s << ": " << add[0][s] << " and " << add[1][s] << " m");
    CHECK(std::abs(add[0][s] - add[1][s]) < 0.5 * threshold);
  }
}

TEST_CASE(
    "COP coarse to fine: three quarters of the steps at half the render size still find "
    "a resting object",
    "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = generated(tmp, "static:12", 5);
  const cop::Timeline t = hit::timeline(b);
  cop::CopSettings settings = resting_object_settings();
  // The generated mug is z up: the paper's ten upright starts (docs/method.md). With the
  // resting faces' forty, on four 96-pixel frames an upside-down mug can fit the masks as well
  // (the invariance test below runs them at full size).
  settings.static_starts = cop::StaticStarts::Paper;
  REQUIRE(settings.coarse_render_size == -1);  // the default: half the render size
  REQUIRE(settings.coarse_fraction == 0.75);
  REQUIRE(settings.coarse_mesh_fraction == 0.25);
  const cop::CopResult r = cop::run_cop(test::context(), t, settings);
  const auto poses = cop::complete_poses(t, cop::pose_samples(r));
  const eval::RunMetrics m = eval::evaluate_run(test::context(), b, poses);
  INFO("ADD " << *m.segments[0].add_m << " m of a " << m.diameter_m << " m object");
  CHECK((*m.segments[0].add_success)[2]);
  // The coarse steps drew the simplified mesh.
  const std::size_t faces = io::load_mesh(b.object.mesh).faces.size() / 3;
  CHECK(r.coarse_faces > 0);
  CHECK(r.coarse_faces * 2 < faces);
  CHECK(r.coarse_mesh_error <= settings.coarse_mesh_error);
  settings.coarse_render_size = 96;
  CHECK_THROWS_WITH(cop::run_cop(test::context(), t, settings),
                    Catch::Contains("must be below the render size 96"));
}
