// `copvk eval` on generated bundles, whose ground truth is exact: the metrics of the true poses,
// of poses moved by known amounts, of a symmetric object turned about its axis; and poses.json
// files that are not what eval expects.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "cop/eigen_pose.h"
#include "copvk/engine/error.h"
#include "eval/metric_summary.h"
#include "eval/run_metrics.h"
#include "hit/bundle.h"
#include "hit/timeline.h"
#include "hot3d/import_bundle.h"
#include "io/triangle_mesh.h"
#include "results/poses_file.h"
#include "results/read_poses.h"
#include "shared_data.h"
#include "support/files.h"
#include "support/ground_truth.h"
#include "support/test_context.h"
#include "synth/generator.h"

namespace {

using copvk::hit::SegmentType;
using copvk::test::truth_in_camera;
using Eigen::Isometry3d;
using Eigen::Vector3d;

copvk::hit::Bundle generated(const copvk::test::TempDir& tmp, const std::string& category,
                             int frames = 40, const std::string& timeline = "") {
  copvk::synth::SynthOptions o;
  o.output = tmp / "hit";
  o.seed = 11;
  o.frames = frames;
  o.category = category;
  if (!timeline.empty()) o.timeline = timeline;
  o.noise = copvk::synth::NoiseLevel::None;
  o.image_scale = 0.5;
  copvk::synth::generate_bundle(copvk::test::context(), o, [](std::size_t, std::size_t) {});
  return copvk::hit::load_bundle(tmp / "hit");
}

// The ground truth with `change` applied in the object frame and `shift` in the camera frame,
// as a run would write it, written and read back.
std::vector<copvk::cop::FramePose> poses_of(const copvk::hit::Bundle& b,
                                            const copvk::test::TempDir& tmp,
                                            const Isometry3d& change, const Vector3d& shift) {
  std::vector<copvk::cop::PoseSample> samples;
  for (std::size_t s = 0; s < b.segments.size(); ++s)
    for (std::size_t i = b.segments[s].first_index; i <= b.segments[s].last_index; ++i) {
      Isometry3d pose = truth_in_camera(b, i) * change;
      pose.pretranslate(shift);
      samples.push_back({i, s, copvk::cop::matrix4(pose), 1.0});
    }
  const auto file = tmp / "poses.json";
  const std::string sha256 = copvk::hit::bundle_sha256(b);
  copvk::results::write_poses_json(
      file, copvk::cop::complete_poses(copvk::hit::timeline(b), samples), {b.name, sha256});
  std::vector<std::string> warnings;
  const auto poses = copvk::results::read_poses_json(file, b, sha256, warnings);
  CHECK(warnings.empty());
  return poses;
}

// Independently of eval: the mean over frames of the mean vertex distance.
double naive_add(const copvk::hit::Bundle& b, const std::vector<copvk::cop::FramePose>& poses) {
  const auto mesh = copvk::io::load_mesh(b.object.mesh);
  double sum = 0;
  for (const auto& p : poses) {
    std::size_t i = 0;
    while (b.frames[i].number != p.frame) ++i;
    const Isometry3d gt = truth_in_camera(b, i),
                     pred = copvk::cop::isometry(p.T_camera_from_object);
    double frame_sum = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vector3d x(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
      frame_sum += (gt * x - pred * (p.scale * x)).norm();
    }
    sum += frame_sum / double(mesh.vertex_count());
  }
  return sum / double(poses.size());
}

const copvk::eval::SegmentMetrics& first_of(const copvk::eval::RunMetrics& run, SegmentType t) {
  for (const auto& m : run.segments)
    if (m.type == t) return m;
  FAIL("no segment of that type");
  return run.segments.front();
}

}  // namespace

TEST_CASE("eval: the true poses score perfectly, and moved ones by the amount moved",
          "[eval][not-sanitized]") {
  copvk::test::TempDir tmp;
  const auto b = generated(tmp, "mug");
  const auto& context = copvk::test::context();

  const auto truth = poses_of(b, tmp, Isometry3d::Identity(), Vector3d::Zero());
  const auto perfect = copvk::eval::evaluate_run(context, b, truth);
  REQUIRE(perfect.segments.size() == b.segments.size());
  REQUIRE(perfect.diameter_m > 0.05);
  std::size_t frames = 0;
  for (const auto& m : perfect.segments) {
    INFO("segment " << m.index);
    frames += m.frames;
    REQUIRE(m.add_m);
    CHECK(*m.add_m < 1e-6);
    CHECK(*m.rotation_deg < 1e-3);
    CHECK(*m.translation_cm < 1e-4);
    CHECK(*m.add_success == std::array<bool, 3>{true, true, true});
    REQUIRE(m.iou);
    // Noise-free masks against the soft silhouette's S > 0.5 at 256 x 256: edges differ only.
    CHECK(*m.iou > 0.9);
    CHECK(m.sca.has_value() == (m.type != SegmentType::Static));
  }
  CHECK(frames == b.frames.size());  // each frame once, a shared boundary frame in one segment
  // Noise-free estimated hands are the ground-truth ones: the same contact agreement.
  const auto& stable = first_of(perfect, SegmentType::Stable);
  REQUIRE(stable.sca);
  REQUIRE(stable.sca_ground_truth);
  CHECK(*stable.sca > 0.5);
  CHECK(*stable.sca == Approx(*stable.sca_ground_truth).margin(0.02));
  CHECK(*stable.sca_add == *stable.sca);
  CHECK(*stable.sca_iou_80 == *stable.sca);

  // 3% of the diameter along the camera's x axis: ADD is that distance in every frame.
  const double d = 0.03 * perfect.diameter_m;
  const auto shifted = poses_of(b, tmp, Isometry3d::Identity(), Vector3d(d, 0, 0));
  const auto near = copvk::eval::evaluate_run(context, b, shifted);
  for (const auto& m : near.segments) {
    INFO("segment " << m.index);
    CHECK(*m.add_m == Approx(d).epsilon(1e-6));
    CHECK(*m.translation_cm == Approx(100 * d).epsilon(1e-6));
    CHECK(*m.add_success == std::array<bool, 3>{false, true, true});
    CHECK(*m.iou < *perfect.segments[m.index].iou);
  }
  CHECK(naive_add(b, shifted) == Approx(d).epsilon(1e-6));

  // 20%: a failure everywhere, and SCA-ADD 0 however the contacts look.
  const auto far = copvk::eval::evaluate_run(
      context, b,
      poses_of(b, tmp, Isometry3d::Identity(), Vector3d(0, 0.2 * perfect.diameter_m, 0)));
  const auto& far_stable = first_of(far, SegmentType::Stable);
  CHECK(*far_stable.add_success == std::array<bool, 3>{false, false, false});
  CHECK(*far_stable.sca_add == 0);

  const auto summaries = copvk::eval::summarise_runs(std::vector{near});
  REQUIRE(summaries.front().group == "all");
  CHECK(summaries.front().segments == b.segments.size());
  CHECK(*summaries.front().add_success[0] == 0);
  CHECK(*summaries.front().add_success[2] == 1);
  for (const auto& s : summaries) CHECK(s.segments > 0);
}

TEST_CASE("eval: a symmetric object turned about its axis has symmetry-aware ADD 0", "[eval]") {
  copvk::test::TempDir tmp;
  auto b = generated(tmp, "glass", 16, "static:8,stable:8");  // a surface of revolution about z
  const Isometry3d turned(Eigen::AngleAxisd(40 * std::numbers::pi / 180, Vector3d::UnitZ()));
  const auto poses = poses_of(b, tmp, turned, Vector3d::Zero());
  const auto& context = copvk::test::context();
  // The generator declares the glass's axis itself; without it, ADD counts the turn.
  REQUIRE(b.object.symmetry.continuous.size() == 1);
  const auto symmetric = copvk::eval::evaluate_run(context, b, poses);
  b.object.symmetry.continuous.clear();
  const auto plain = copvk::eval::evaluate_run(context, b, poses);
  CHECK(symmetric.symmetries == 360);
  for (std::size_t s = 0; s < b.segments.size(); ++s) {
    INFO("segment " << s);
    CHECK(*plain.segments[s].add_m > 0.01);
    CHECK(*plain.segments[s].rotation_deg == Approx(40).epsilon(1e-6));
    CHECK(*symmetric.segments[s].add_m < 1e-6);
    CHECK(*symmetric.segments[s].add_plain_m == Approx(*plain.segments[s].add_m));
    CHECK(*symmetric.segments[s].rotation_deg < 1e-3);
    // The 32-sided glass turned by 40 degrees covers nearly the same pixels.
    CHECK(*symmetric.segments[s].iou > 0.85);
  }
}

TEST_CASE("eval: poses.json files that do not fit the bundle are rejected, naming the problem",
          "[eval]") {
  copvk::test::TempDir tmp;
  const auto b = generated(tmp, "mug", 16, "static:8,stable:8");
  poses_of(b, tmp, Isometry3d::Identity(), Vector3d::Zero());
  const auto file = tmp / "poses.json";
  const std::string good = copvk::test::read_file(file);
  const auto rejected = [&](const std::string& text) {
    std::ofstream(tmp / "bad.json") << text;
    std::vector<std::string> warnings;
    return copvk::test::error_message([&] {
      copvk::results::read_poses_json(tmp / "bad.json", b, copvk::hit::bundle_sha256(b), warnings);
    });
  };
  auto doc = nlohmann::json::parse(good);
  CHECK_THAT(rejected("{"), Catch::Contains("not valid JSON"));
  auto v2 = doc;
  v2["copvk_poses"] = 2;
  CHECK_THAT(rejected(v2.dump()), Catch::Contains("copvk_poses: format version"));
  auto missing = doc;
  missing["frames"].erase(3);
  CHECK_THAT(rejected(missing.dump()), Catch::Contains("has no record"));
  auto twice = doc;
  twice["frames"].push_back(twice["frames"][0]);
  CHECK_THAT(rejected(twice.dump()), Catch::Contains("a second record"));
  auto skewed = doc;
  skewed["frames"][2]["T_camera_from_object"][0] = 2.0;
  CHECK_THAT(rejected(skewed.dump()), Catch::Contains("frames[2].T_camera_from_object"));
  auto outside = doc;
  outside["frames"][0]["segment"] = b.segments.size() - 1;
  CHECK_THAT(rejected(outside.dump()), Catch::Contains("lies outside its segment"));
  auto scale = doc;
  scale["frames"][1]["scale"] = -1;
  CHECK_THAT(rejected(scale.dump()), Catch::Contains("frames[1].scale"));
}

TEST_CASE("eval: poses made from another bundle are refused, even where frames and segments fit",
          "[eval]") {
  copvk::test::TempDir tmp;
  const auto b = generated(tmp, "mug", 16, "static:8,stable:8");
  poses_of(b, tmp, Isometry3d::Identity(), Vector3d::Zero());
  const auto file = tmp / "poses.json";
  // The same bundle but for one file's content: its name in hit.json.
  std::filesystem::copy(tmp / "hit", tmp / "other", std::filesystem::copy_options::recursive);
  auto doc = nlohmann::json::parse(copvk::test::read_file(tmp / "other" / "hit.json"));
  doc["name"] = "another timeline";
  std::ofstream(tmp / "other" / "hit.json") << doc.dump();
  const auto other = copvk::hit::load_bundle(tmp / "other");
  REQUIRE(other.frames.size() == b.frames.size());
  REQUIRE(other.segments.size() == b.segments.size());
  const std::string other_sha256 = copvk::hit::bundle_sha256(other);
  CHECK(other_sha256 != copvk::hit::bundle_sha256(b));
  CHECK(other_sha256.size() == 64);
  std::vector<std::string> warnings;
  CHECK_THAT(copvk::test::error_message(
                 [&] { copvk::results::read_poses_json(file, other, other_sha256, warnings); }),
             Catch::Contains("bundle.sha256: these poses were made from the bundle \"" + b.name) &&
                 Catch::Contains("not from " + (tmp / "other").string()));
  // The digest sees a file's bytes, not only hit.json.
  std::filesystem::copy(tmp / "hit", tmp / "third", std::filesystem::copy_options::recursive);
  const auto third = copvk::hit::load_bundle(tmp / "third");
  CHECK(copvk::hit::bundle_sha256(third) == copvk::hit::bundle_sha256(b));
  std::ofstream(third.files.front(), std::ios::app) << " ";
  CHECK(copvk::hit::bundle_sha256(third) != copvk::hit::bundle_sha256(b));
  // A poses.json from before the digest: read, with a warning that it could not be checked.
  auto old = nlohmann::json::parse(copvk::test::read_file(file));
  old.erase("bundle");
  std::ofstream(tmp / "old.json") << old.dump();
  CHECK(copvk::results::read_poses_json(tmp / "old.json", other, other_sha256, warnings).size() ==
        old["frames"].size());
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains("names no bundle"));
}

TEST_CASE("eval: the real HOT3D sample's own poses", "[data]") {
  if (!shared_data_available()) return;
  copvk::test::TempDir tmp;
  copvk::hot3d::ImportOptions o;
  o.sequence = kSharedData / "hot3d_sample/Quest3/P0002_273c2819";
  o.objects = kSharedData / "objects/hot3d";
  o.output = tmp / "hit";
  o.scale = 0.5;
  const auto& context = copvk::test::context();
  copvk::hot3d::import_hot3d_sample(context, o, [] {});
  const auto b = copvk::hit::load_bundle(tmp / "hit");
  REQUIRE(b.object.diameter);
  const auto run = copvk::eval::evaluate_run(
      context, b, poses_of(b, tmp, Isometry3d::Identity(), Vector3d::Zero()));
  REQUIRE(run.diameter_from_bundle);
  CHECK(run.diameter_m == Approx(*b.object.diameter));
  REQUIRE(run.segments.size() == 1);
  const auto& grasp = run.segments[0];
  CHECK(grasp.type == SegmentType::Stable);
  CHECK(*grasp.add_m < 1e-6);
  // A small object, mostly hidden by the hand: the silhouette's edge is a larger share.
  CHECK(*grasp.iou > 0.85);
  // The estimated hands are HOT3D's own: the predicted object's contacts are the data's.
  REQUIRE(grasp.sca);
  CHECK(*grasp.sca > 0.5);
  CHECK(*grasp.sca == Approx(*grasp.sca_ground_truth).margin(1e-6));
}

TEST_CASE("eval: summaries average over segments, per type and per category", "[eval]") {
  const auto segment = [](SegmentType type, std::optional<double> add, double iou,
                          std::optional<double> sca) {
    copvk::eval::SegmentMetrics m;
    m.type = type;
    m.add_m = add;
    if (add) m.add_success = std::array<bool, 3>{*add < 0.001, *add < 0.005, *add < 0.01};
    m.iou = iou;
    m.sca = sca;
    if (sca && add) m.sca_add = *sca * double((*m.add_success)[2]);
    return m;
  };
  copvk::eval::RunMetrics mug, pan;
  mug.category = "mug";
  pan.category = "pan";
  mug.segments = {segment(SegmentType::Static, 0.002, 0.9, std::nullopt),
                  segment(SegmentType::Stable, 0.02, 0.7, 0.5)};
  pan.segments = {segment(SegmentType::Stable, 0.004, 0.8, 0.9),
                  segment(SegmentType::Stable, std::nullopt, 0.6, 0.3)};
  const auto s = copvk::eval::summarise_runs(std::vector{mug, pan});
  std::vector<std::string> groups;
  for (const auto& g : s) groups.push_back(g.group);
  CHECK(groups == std::vector<std::string>{"all", "static", "stable", "mug", "mug static",
                                           "mug stable", "pan", "pan stable"});
  const auto& all = s[0];
  CHECK(all.segments == 4);
  CHECK(all.with_pose == 3);
  CHECK(*all.add_success[2] == Approx(2.0 / 3.0));  // 0.002 and 0.004 under 1 cm
  CHECK(*all.add_success[1] == Approx(2.0 / 3.0));
  CHECK(*all.add_success[0] == 0);
  CHECK(*all.iou == Approx(0.75));
  CHECK(all.with_sca == 3);
  CHECK(*all.sca == Approx((0.5 + 0.9 + 0.3) / 3));
  CHECK(*all.sca_add == Approx((0 + 0.9) / 2));  // the segment without ground truth has none
  const auto& pan_stable = s[7];
  CHECK(pan_stable.segments == 2);
  CHECK(*pan_stable.add_m == Approx(0.004));
  CHECK(*pan_stable.iou == Approx(0.7));
  // One category: no per-category groups, they would repeat "all".
  CHECK(copvk::eval::summarise_runs(std::vector{mug}).size() == 3);
}
