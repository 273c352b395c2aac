// The pose metrics of docs/method.md ("Metrics") on hand-computed cases: ADD of known pose
// errors, symmetry-aware ADD of symmetric objects turned about their axes, rotation and
// translation errors, the diameter, and the occlusion-aware IoU with ignored pixels.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "copvk/engine/error.h"
#include "copvk/engine/silhouette_renderer.h"
#include "copvk/optim/metrics/pose_metrics.h"

namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// n points on a circle of radius r about the z axis through `centre`, at height z.
std::vector<Vector3d> ring(int n, double r, double z, const Vector3d& centre = Vector3d::Zero()) {
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + 0.25) / n;
    out.push_back(centre + Vector3d(r * std::cos(a), r * std::sin(a), z));
  }
  return out;
}

Isometry3d some_pose() {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Vector3d(0.1, -0.05, 0.6);
  return T;
}

const std::vector<Isometry3d> kIdentityOnly = {Isometry3d::Identity()};

}  // namespace

TEST_CASE("pose metrics: a translation error of d gives ADD d", "[metrics]") {
  const auto points = ring(24, 0.04, 0.02);
  const Isometry3d gt = some_pose();
  Isometry3d pred = gt;
  pred.translation() += Vector3d(0.003, -0.004, 0);  // |d| = 5 mm
  const auto e = copvk::pose_error(gt, pred, 1.0, points, kIdentityOnly);
  CHECK(e.add == Approx(0.005).epsilon(1e-12));
  CHECK(e.translation == Approx(0.005).epsilon(1e-12));
  CHECK(e.rotation_deg == Approx(0).margin(1e-6));
}

TEST_CASE("pose metrics: a rotation about the ring's axis moves each point by a chord",
          "[metrics]") {
  const double r = 0.05, angle = 30 * kPi / 180;
  const auto points = ring(36, r, 0.0);
  const Isometry3d gt = some_pose();
  const Isometry3d pred = gt * AngleAxisd(angle, Vector3d::UnitZ());
  const auto e = copvk::pose_error(gt, pred, 1.0, points, kIdentityOnly);
  CHECK(e.add == Approx(2 * r * std::sin(angle / 2)).epsilon(1e-12));
  CHECK(e.rotation_deg == Approx(30).epsilon(1e-9));
  CHECK(e.translation == Approx(0).margin(1e-12));
}

TEST_CASE("pose metrics: a predicted scale s off by 10% moves each point by 0.1 |v|", "[metrics]") {
  const auto points = ring(12, 0.05, 0.0);  // all at distance 0.05 from the origin
  const Isometry3d gt = some_pose();
  const auto e = copvk::pose_error(gt, gt, 1.1, points, kIdentityOnly);
  CHECK(e.add == Approx(0.005).epsilon(1e-12));
}

TEST_CASE("pose metrics: a continuously symmetric object turned about its axis has ADD-S 0",
          "[metrics]") {
  // A cylinder-like point set about an axis that is not the frame's z axis: tilted, through an
  // offset point, as BOP's models_info.json may state it.
  const Vector3d offset(0.01, -0.02, 0.005);
  const Vector3d axis = Vector3d(0.2, 0.1, 1).normalized();
  const Eigen::Quaterniond to_axis = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis);
  std::vector<Vector3d> points;
  for (double z : {-0.03, 0.0, 0.04})
    for (const Vector3d& p : ring(20, 0.035, z)) points.push_back(offset + to_axis * p);
  const std::vector<copvk::ContinuousSymmetry> continuous = {{3 * axis, offset}};
  const auto symmetries = copvk::symmetry_transforms({}, continuous);
  REQUIRE(symmetries.size() == 360);
  CHECK(symmetries[0].isApprox(Isometry3d::Identity()));

  const Isometry3d gt = some_pose();
  for (double degrees : {90.0, 37.3, 181.6}) {
    const Isometry3d about_axis = Eigen::Translation3d(offset) *
                                  AngleAxisd(degrees * kPi / 180, axis) *
                                  Eigen::Translation3d(-offset);
    const Isometry3d pred = gt * about_axis;
    const auto plain = copvk::pose_error(gt, pred, 1.0, points, kIdentityOnly);
    const auto symmetric = copvk::pose_error(gt, pred, 1.0, points, symmetries);
    INFO(degrees << " degrees");
    CHECK(plain.add > 0.02);
    // Whole degrees are in the discretisation exactly; others within half a step.
    const double bound = std::floor(degrees) == degrees ? 1e-12 : 2 * 0.035 * std::sin(kPi / 720);
    CHECK(symmetric.add <= bound);
    CHECK(symmetric.rotation_deg <= (std::floor(degrees) == degrees ? 1e-6 : 0.5 + 1e-9));
  }
}

TEST_CASE("pose metrics: discrete symmetries, composed with continuous ones", "[metrics]") {
  // A box 6 x 4 x 2 cm: turned by 180 degrees about z it looks the same.
  std::vector<Vector3d> points;
  for (double x : {-0.03, 0.03})
    for (double y : {-0.02, 0.02})
      for (double z : {-0.01, 0.01}) points.push_back({x, y, z});
  const Isometry3d half_turn(AngleAxisd(kPi, Vector3d::UnitZ()));
  const Isometry3d gt = some_pose();
  const auto discrete = copvk::symmetry_transforms(std::vector<Isometry3d>{half_turn}, {});
  REQUIRE(discrete.size() == 2);
  const auto e = copvk::pose_error(gt, gt * half_turn, 1.0, points, discrete);
  CHECK(e.add == Approx(0).margin(1e-12));
  CHECK(e.symmetry == 1);
  // A quarter turn is not a symmetry: each corner moves to another place.
  const Isometry3d quarter(AngleAxisd(kPi / 2, Vector3d::UnitZ()));
  CHECK(copvk::pose_error(gt, gt * quarter, 1.0, points, discrete).add > 0.01);

  const std::vector<copvk::ContinuousSymmetry> about_x = {{Vector3d::UnitX(), Vector3d::Zero()}};
  CHECK(copvk::symmetry_transforms(std::vector<Isometry3d>{half_turn}, about_x, 8).size() == 16);
  CHECK_THROWS_AS(
      copvk::symmetry_transforms(
          {}, std::vector<copvk::ContinuousSymmetry>{{Vector3d::Zero(), Vector3d::Zero()}}),
      copvk::Error);
}

TEST_CASE("pose metrics: diameter is the largest distance between two points", "[metrics]") {
  std::vector<Vector3d> cube;
  for (double x : {0.0, 0.1})
    for (double y : {0.0, 0.1})
      for (double z : {0.0, 0.1}) cube.push_back({x, y, z});
  CHECK(copvk::diameter(cube) == Approx(0.1 * std::sqrt(3.0)).epsilon(1e-12));
  CHECK(copvk::diameter(std::vector<Vector3d>{{1, 2, 3}}) == 0);
}

TEST_CASE("pose metrics: occlusion-aware IoU leaves ignored pixels out", "[metrics]") {
  using copvk::Label;
  const std::vector<std::uint8_t> labels = {
      std::uint8_t(Label::Object), std::uint8_t(Label::Object), std::uint8_t(Label::Background),
      std::uint8_t(Label::Ignored), std::uint8_t(Label::Background)};
  // Predicted (S > 0.5): pixels 0, 2, 3. Pixel 3 is ignored; 0.5 itself is not object.
  const std::vector<float> silhouette = {0.9f, 0.2f, 0.7f, 0.99f, 0.5f};
  const auto iou = copvk::occlusion_aware_iou(silhouette, labels);
  REQUIRE(iou);
  CHECK(*iou == Approx(1.0 / 3.0));
  // Nothing predicted and no object: undefined, not 0 or 1.
  const std::vector<std::uint8_t> background(5, std::uint8_t(Label::Background));
  CHECK_FALSE(copvk::occlusion_aware_iou(std::vector<float>(5, 0.0f), background));
  CHECK_THROWS_AS(copvk::occlusion_aware_iou(std::vector<float>(4, 0.0f), labels), copvk::Error);
}
