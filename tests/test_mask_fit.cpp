// Poses fitted to the object masks alone: the frames of a grasp whose hand is not seen, fitted
// from their neighbours instead of holding the last pose while the hand carries the object on,
// and a grasp's start followed from the static segment through the pick-up.
#include <catch2/catch.hpp>

#include <algorithm>

#include "cop/eigen_pose.h"
#include "cop/tracked_start.h"
#include "copvk/cop/segment_input.h"
#include "copvk/cop/unseen_hand_frames.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "eval/ground_truth_pose.h"
#include "hit/bundle.h"
#include "hit/object_mesh.h"
#include "hit/timeline.h"
#include "support/files.h"
#include "support/ground_truth.h"
#include "support/test_context.h"
#include "synth/generator.h"

using namespace copvk;

namespace {

constexpr int kRenderSize = 96;

hit::Bundle pick_up_and_grasp(const test::TempDir& tmp) {
  synth::SynthOptions o;
  o.output = tmp / "hit";
  o.seed = 4;
  o.timeline = "static:8,unstable:8,stable:16";
  o.frames = 32;
  o.noise = synth::NoiseLevel::None;
  o.image_scale = 0.5;
  synth::generate_bundle(test::context(), o, [](std::size_t, std::size_t) {});
  return hit::load_bundle(tmp / "hit");
}

SegmentEnergies mask_energies(const hit::Bundle& b) {
  const io::TriangleMesh mesh = hit::object_mesh_metres(b);
  RenderSettings render;
  render.width = render.height = kRenderSize;
  return SegmentEnergies(
      test::context(),
      {mesh.vertices, mesh.faces, angle_weighted_normals(mesh.vertices, mesh.faces)}, render);
}

// The true pose at every frame whose segment can use it, as if COP had solved each exactly.
std::vector<cop::PoseSample> truth_samples(const hit::Bundle& b,
                                           const std::vector<std::size_t>& unseen) {
  std::vector<cop::PoseSample> out;
  for (std::size_t s = 0; s < b.segments.size(); ++s)
    for (std::size_t i = b.segments[s].first_index; i <= b.segments[s].last_index; ++i)
      if (std::find(unseen.begin(), unseen.end(), i) == unseen.end())
        out.push_back({i, s, cop::matrix4(test::truth_in_camera(b, i)), 1.0});
  return out;
}

// ADD (metres) over `frames` of the poses completed from `samples`.
double add_over(const hit::Bundle& b, const std::vector<cop::PoseSample>& samples,
                const std::vector<std::size_t>& frames) {
  const auto poses = cop::complete_poses(hit::timeline(b), samples);
  std::vector<Eigen::Isometry3d> camera_from_object;
  for (std::size_t i : frames) {
    const auto it = std::find_if(poses.begin(), poses.end(),
                                 [&](const auto& p) { return p.frame == b.frames[i].number; });
    REQUIRE(it != poses.end());
    camera_from_object.push_back(cop::isometry(it->T_camera_from_object));
  }
  return *eval::mean_add_m(b, eval::eval_object(b), frames, camera_from_object, 1.0);
}

}  // namespace

TEST_CASE("Frames whose hand is not seen are fitted to the object mask from their neighbours",
          "[cop]") {
  test::TempDir tmp;
  hit::Bundle b = pick_up_and_grasp(tmp);
  REQUIRE(b.segments.back().type == hit::SegmentType::Stable);
  const hit::Segment& grasp = b.segments.back();
  CHECK(cop::unseen_hand_frames(hit::timeline(b)).empty());

  // The hand estimator loses the hand for four frames early in the grasp, and for its last
  // eight, while the hand carries the object on: nothing follows it there but the mask.
  REQUIRE(grasp.last_index - grasp.first_index >= 14);
  std::vector<std::size_t> middle, end;
  for (std::size_t i = grasp.first_index + 2; i < grasp.first_index + 6; ++i) middle.push_back(i);
  for (std::size_t i = grasp.last_index - 7; i <= grasp.last_index; ++i) end.push_back(i);
  std::vector<std::size_t> lost = middle;
  lost.insert(lost.end(), end.begin(), end.end());
  for (std::size_t i : lost) {
    b.hands.at(*grasp.hand).T_camera_from_hand[i].reset();
    REQUIRE(b.frames[i].object_visible);
  }
  const cop::Timeline t = hit::timeline(b);
  CHECK(cop::unseen_hand_frames(t) == lost);

  const std::vector<cop::PoseSample> samples = truth_samples(b, lost);
  const double held = add_over(b, samples, end);
  const double interpolated = add_over(b, samples, middle);
  const double diameter = eval::eval_object(b).diameter_m;
  INFO("held from the last seen frame: ADD "
       << held << " m of a " << diameter << " m object; interpolated: " << interpolated << " m");
  REQUIRE(held > 0.1 * diameter);  // the object moves on in the hand

  SegmentEnergies energies = mask_energies(b);
  auto tracked = cop::track_unseen_hand_frames(energies, t, samples, kRenderSize, {});
  REQUIRE(tracked.size() == lost.size());
  std::sort(tracked.begin(), tracked.end(), [](const auto& x, const auto& y) {
    return x.fit.pose.frame_index < y.fit.pose.frame_index;
  });
  std::vector<cop::PoseSample> with_tracked = samples;
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const cop::MaskFit& f = tracked[k].fit;
    CHECK(f.pose.frame_index == lost[k]);
    CHECK(tracked[k].segment == b.segments.size() - 1);
    CHECK(f.has_mask);
    CHECK(f.pose.scale == 1.0);
    CHECK(f.iou >= f.start_iou);
    CHECK(f.iou > 0.8);
    with_tracked.push_back({f.pose.frame_index, tracked[k].segment,
                            cop::matrix4(f.pose.T_camera_from_object), f.pose.scale, true});
  }
  const double fitted_end = add_over(b, with_tracked, end);
  const double fitted_middle = add_over(b, with_tracked, middle);
  INFO("fitted: ADD " << fitted_end << " m at the end, " << fitted_middle << " m in the middle");
  CHECK(fitted_end < 0.1 * diameter);
  CHECK(fitted_end < 0.4 * held);
  CHECK(fitted_middle < interpolated);

  const auto poses = cop::complete_poses(t, with_tracked);
  std::size_t mask_only = 0;
  for (const auto& p : poses) mask_only += p.mask_only;
  CHECK(mask_only == lost.size());
}

TEST_CASE("A grasp's tracked start follows the object from the static segment by its masks",
          "[cop]") {
  test::TempDir tmp;
  const hit::Bundle b = pick_up_and_grasp(tmp);
  REQUIRE(b.segments.size() == 3);
  REQUIRE(b.segments[1].type == hit::SegmentType::Unstable);
  const hit::Segment &rest = b.segments[0], &grasp = b.segments[2];
  const Eigen::Isometry3d world_from_object =
      cop::isometry(*b.ground_truth->T_world_from_object[rest.last_index]);
  const cop::Timeline t = hit::timeline(b);
  const auto grasp_in = cop::segment_input(t, grasp, 6, kRenderSize);
  SegmentEnergies energies = mask_energies(b);
  const auto start =
      cop::tracked_start(energies, t, 0, world_from_object, 1.0, 2, grasp_in, kRenderSize, {});
  REQUIRE(start);
  CHECK_THAT(start->source, Catch::StartsWith("tracked from segment 0 (static), "));
  CHECK(start->scale == 1.0);
  CHECK(start->per_frame.empty());

  // Against the truth at the grasp's first frame, in the hand frame: the start and the object
  // left where it rested.
  const std::size_t g = grasp.first_index;
  const Eigen::Isometry3d camera_from_hand = *cop::camera_from_segment_frame(t, grasp, g);
  const eval::EvalObject object = eval::eval_object(b);
  const auto add = [&](const Eigen::Isometry3d& hand_from_object) {
    const Eigen::Isometry3d pose = camera_from_hand * hand_from_object;
    const std::size_t frame = g;
    return *eval::mean_add_m(b, object, {&frame, 1}, {&pose, 1}, 1.0);
  };
  const Eigen::Isometry3d left_at_rest = camera_from_hand.inverse() *
                                         cop::isometry(*b.frames[g].T_world_from_camera).inverse() *
                                         world_from_object;
  const double rested = add(left_at_rest), followed = add(start->T_frame_from_object);
  INFO("ADD at the grasp's first frame: " << followed << " m followed, " << rested
                                          << " m left at rest, of a " << object.diameter_m
                                          << " m object");
  REQUIRE(rested > 0.1 * object.diameter_m);  // lifted during the pick-up
  CHECK(followed < 0.1 * object.diameter_m);
  CHECK(followed < 0.3 * rested);

  // Without a camera pose at the static segment's edge there is no world to carry it through.
  cop::Timeline no_camera = t;
  no_camera.frames[rest.last_index].T_world_from_camera.reset();
  CHECK_FALSE(cop::tracked_start(energies, no_camera, 0, world_from_object, 1.0, 2, grasp_in,
                                 kRenderSize, {}));
}
