#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/solver/segment_energies.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

using Pose = std::array<float, 16>;
constexpr int kSize = 64;

Pose to_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose p{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p[4 * i + j] = float(R(i, j));
    p[4 * i + 3] = float(t[i]);
  }
  p[15] = 1;
  return p;
}

Eigen::Matrix3d rotation_of(const Pose& p) {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = p[4 * i + j];
  return R;
}

// A 3 cm ball held in a hand frame 40 cm in front of the camera over T frames, masks from a
// slightly different pose with an occluder band, and contact vertices around the ball.
struct Scene {
  ObjectMesh object;
  SegmentFrames frames;
  std::vector<Pose> poses;
  std::vector<float> scales;
};

Scene make_scene(std::uint32_t K, std::uint32_t T, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  Scene s;
  const test::Mesh ball = test::icosphere(2, 0.03f);
  s.object = {ball.vertices, ball.faces, angle_weighted_normals(ball.vertices, ball.faces)};
  s.frames.frames = T;
  const Intrinsics crop{150, 150, kSize / 2.0f, kSize / 2.0f};
  SilhouetteRenderer truth(test::context(), ball.vertices, ball.faces, {kSize, kSize});
  HandContacts hand;
  hand.frames = T;
  for (std::uint32_t r = 0; r <= 8; ++r) hand.region_offsets.push_back(3 * r);
  for (std::uint32_t t = 0; t < T; ++t) {
    const Eigen::Matrix3d Rc(Eigen::AngleAxisd(0.2 * n(rng), Eigen::Vector3d::UnitY()));
    s.frames.T_camera_from_frame.push_back(to_pose(Rc, {0.01 * n(rng), 0.01 * n(rng), 0.4}));
    s.frames.crop_intrinsics.push_back(crop);
    const Pose truth_pose = to_pose(Eigen::Matrix3d::Identity(), {0.004 * n(rng), 0, 0});
    View view{s.frames.T_camera_from_frame[t], 1.0f, crop};
    view.T_camera_from_object = [&] {
      Pose c{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          for (int k = 0; k < 4; ++k)
            c[4 * i + j] += s.frames.T_camera_from_frame[t][4 * i + k] * truth_pose[4 * k + j];
      return c;
    }();
    const auto silhouette = truth.render(std::span(&view, 1));
    const std::vector<double> sd(silhouette.begin(), silhouette.end());
    const auto labels = test::labels_from(sd, kSize, kSize, rng);
    s.frames.labels.insert(s.frames.labels.end(), labels.begin(), labels.end());
    for (std::uint32_t c = 0; c < 24; ++c) {
      Eigen::Vector3d d(n(rng), n(rng), n(rng));
      d.normalize();
      const Eigen::Vector3d p = d * (0.028 + 0.01 * std::abs(n(rng)));
      for (int i = 0; i < 3; ++i) {
        hand.positions.push_back(float(p[i]));
        hand.normals.push_back(float(-d[i]));
      }
    }
  }
  s.frames.hand = hand;
  for (std::uint32_t i = 0; i < K * T; ++i) {
    const Eigen::Matrix3d R(
        Eigen::AngleAxisd(0.2 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()));
    s.poses.push_back(to_pose(R, {0.005 * n(rng), 0.005 * n(rng), 0.005 * n(rng)}));
  }
  for (std::uint32_t k = 0; k < K; ++k) s.scales.push_back(float(1 + 0.1 * n(rng)));
  return s;
}

}  // namespace

// E_push jumps wherever an object vertex's 3 nearest contact vertices change (its score is
// the mean over them), so finite differences of the pose are meaningless for it; its vertex
// gradients are checked against the reference in test_geometry.cpp and go through the same
// chain as the other terms (next test). E_pull's nearest vertex changes far more rarely. The
// margin is the float noise of the GPU energies over a 0.1 mm (0.1 mrad) step.
TEST_CASE("segment energies: per-pose gradients match finite differences", "[optim]") {
  Scene s = make_scene(2, 3, 11);
  SegmentEnergies energies(test::context(), s.object, {kSize, kSize});
  energies.set_segment(s.frames);
  SegmentWeights smooth;
  smooth.geometry.push = false;
  const SegmentEvaluation e = energies.evaluate(s.poses, s.scales, smooth);
  const SegmentEvaluation with_push = energies.evaluate(s.poses, s.scales);
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(e.mask[k] > 0);
    REQUIRE(e.stable_grasp[k] > 0);
    REQUIRE(with_push.push[k] > 0);
    REQUIRE(e.pull[k] > 0);
    CHECK(with_push.total[k] ==
          Approx(e.mask[k] + e.stable_grasp[k] + with_push.push[k] + e.pull[k]));
    double views = 0;
    for (std::size_t t = 0; t < 3; ++t) views += e.mask_per_view[k * 3 + t];
    CHECK(views == Approx(e.mask[k]));
  }
  const auto total_at = [&](const std::vector<Pose>& poses, const std::vector<float>& scales) {
    const SegmentEvaluation x = energies.evaluate(poses, scales, smooth);
    return x.total[0] + x.total[1];
  };
  const double h = 1e-4;
  for (std::size_t i : {0u, 4u}) {
    INFO("pose " << i);
    for (int axis = 0; axis < 3; ++axis) {
      INFO("axis " << axis);
      auto plus = s.poses, minus = s.poses;
      plus[i][4 * axis + 3] += float(h);
      minus[i][4 * axis + 3] -= float(h);
      const double fd = (total_at(plus, s.scales) - total_at(minus, s.scales)) / (2 * h);
      CHECK(e.grad[i].translation[axis] == Approx(fd).epsilon(2e-2).margin(2e-2));
      // A small rotation about `axis` on the left: dE/domega = sum_ij G_ij ([w]x R)_ij.
      const Eigen::Vector3d w = Eigen::Vector3d::Unit(axis);
      const Eigen::Matrix3d R = rotation_of(s.poses[i]);
      const Eigen::Vector3d t(s.poses[i][3], s.poses[i][7], s.poses[i][11]);
      plus[i] = to_pose(Eigen::AngleAxisd(h, w).toRotationMatrix() * R, t);
      minus[i] = to_pose(Eigen::AngleAxisd(-h, w).toRotationMatrix() * R, t);
      auto restore = s.poses;
      restore[i] = plus[i];
      const double e_plus = total_at(restore, s.scales);
      restore[i] = minus[i];
      const double fd_rot = (e_plus - total_at(restore, s.scales)) / (2 * h);
      Eigen::Matrix3d skew;
      skew << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
      const double analytic = (e.grad[i].rotation.array() * (skew * R).array()).sum();
      CHECK(analytic == Approx(fd_rot).epsilon(2e-2).margin(2e-2));
    }
  }
  auto up = s.scales, down = s.scales;
  up[1] += float(h);
  down[1] -= float(h);
  double analytic_scale = 0;
  for (std::size_t t = 0; t < 3; ++t) analytic_scale += e.grad[3 + t].scale;
  CHECK(analytic_scale == Approx((total_at(s.poses, up) - total_at(s.poses, down)) / (2 * h))
                              .epsilon(2e-2)
                              .margin(1e-2));
}

TEST_CASE("segment energies: terms and weights switch the energies they should", "[optim]") {
  Scene s = make_scene(1, 2, 12);
  SegmentEnergies energies(test::context(), s.object, {kSize, kSize});
  energies.set_segment(s.frames);
  const SegmentEvaluation all = energies.evaluate(s.poses, s.scales);
  SegmentWeights weighted;
  weighted.geometry.stable_grasp_weight = 2.5f;
  weighted.geometry.physical_weight = 0.4f;
  const SegmentEvaluation w = energies.evaluate(s.poses, s.scales, weighted);
  CHECK(w.mask[0] == Approx(all.mask[0]));
  CHECK(w.stable_grasp[0] == Approx(2.5 * all.stable_grasp[0]).epsilon(1e-5));
  CHECK(w.push[0] == Approx(0.4 * all.push[0]).epsilon(1e-5));
  CHECK(w.pull[0] == Approx(0.4 * all.pull[0]).epsilon(1e-5));
  SegmentWeights mask_only;
  mask_only.geometry = {false, false, false};
  const SegmentEvaluation m = energies.evaluate(s.poses, s.scales, mask_only);
  CHECK(m.stable_grasp[0] == 0.0);
  CHECK(m.push[0] == 0.0);
  CHECK(m.pull[0] == 0.0);
  CHECK(m.total[0] == Approx(all.mask[0]));
  SegmentWeights geometry_only;
  geometry_only.mask = false;
  const SegmentEvaluation g = energies.evaluate(s.poses, s.scales, geometry_only);
  CHECK(g.mask[0] == 0.0);
  // Gradients add up: mask-only plus geometry-only is the whole.
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    CHECK((m.grad[i].translation + g.grad[i].translation - all.grad[i].translation).norm() <=
          1e-4 * all.grad[i].translation.norm() + 1e-9);
    CHECK((m.grad[i].rotation + g.grad[i].rotation - all.grad[i].rotation).norm() <=
          1e-4 * all.grad[i].rotation.norm() + 1e-9);
  }
  // A static segment: no hand, E_mask only.
  s.frames.hand.reset();
  energies.set_segment(s.frames);
  const SegmentEvaluation st = energies.evaluate(s.poses, s.scales);
  CHECK(st.total[0] == Approx(all.mask[0]));
}

TEST_CASE("segment energies: the hand-object terms at their own poses", "[optim]") {
  // PoseLayout::CorrectedHand: the masks see one set of poses, the geometric terms another.
  Scene s = make_scene(2, 3, 21);
  SegmentEnergies energies(test::context(), s.object, {kSize, kSize});
  energies.set_segment(s.frames);
  std::vector<Pose> elsewhere = s.poses;
  for (std::size_t i = 0; i < elsewhere.size(); ++i) elsewhere[i][3] += 0.003f * float(i + 1);
  const SegmentEvaluation split = energies.evaluate(s.poses, s.scales, {}, elsewhere);
  SegmentWeights mask_only, geometry_only;
  mask_only.geometry = {false, false, false};
  geometry_only.mask = false;
  const SegmentEvaluation m = energies.evaluate(s.poses, s.scales, mask_only);
  const SegmentEvaluation g = energies.evaluate(elsewhere, s.scales, geometry_only);
  REQUIRE(split.geometry_grad.size() == s.poses.size());
  CHECK(m.geometry_grad.empty());
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(split.mask[k] == Approx(m.mask[k]));
    CHECK(split.stable_grasp[k] == Approx(g.stable_grasp[k]));
    CHECK(split.push[k] == Approx(g.push[k]));
    CHECK(split.pull[k] == Approx(g.pull[k]));
    CHECK(g.pull[k] > 0);
  }
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    CHECK((split.grad[i].translation - m.grad[i].translation).norm() <=
          1e-5 * m.grad[i].translation.norm() + 1e-9);
    CHECK((split.grad[i].rotation - m.grad[i].rotation).norm() <=
          1e-5 * m.grad[i].rotation.norm() + 1e-9);
    CHECK(split.grad[i].scale == Approx(m.grad[i].scale).margin(1e-9));
    CHECK((split.geometry_grad[i].translation - g.grad[i].translation).norm() <=
          1e-5 * g.grad[i].translation.norm() + 1e-9);
    CHECK((split.geometry_grad[i].rotation - g.grad[i].rotation).norm() <=
          1e-5 * g.grad[i].rotation.norm() + 1e-9);
    CHECK(split.geometry_grad[i].scale == Approx(g.grad[i].scale).margin(1e-9));
  }
  CHECK(g.grad[0].translation.norm() > 0);
  CHECK_THROWS_WITH(energies.evaluate(s.poses, s.scales, {}, std::span(elsewhere).first(2)),
                    Contains("geometry poses"));
}

TEST_CASE("segment energies reject inconsistent segments clearly", "[optim][errors]") {
  Scene s = make_scene(1, 2, 13);
  SegmentEnergies energies(test::context(), s.object, {kSize, kSize});
  CHECK_THROWS_WITH(energies.evaluate(s.poses, s.scales), Contains("set_segment() before"));
  SegmentFrames bad = s.frames;
  bad.labels.pop_back();
  CHECK_THROWS_WITH(energies.set_segment(bad), Contains("label pixels"));
  bad = s.frames;
  bad.crop_intrinsics.pop_back();
  CHECK_THROWS_WITH(energies.set_segment(bad), Contains("crop intrinsics"));
  bad = s.frames;
  bad.hand->frames = 3;
  CHECK_THROWS_WITH(energies.set_segment(bad), Contains("the hand has 3 frames"));
  energies.set_segment(s.frames);
  CHECK_THROWS_WITH(energies.evaluate(std::span(s.poses).first(1), s.scales),
                    Contains("expected K x T = 2"));
  CHECK_THROWS_WITH(energies.evaluate(s.poses, std::vector<float>{-1.0f}),
                    Contains("positive finite"));
}
