// COP's choices that need no optimisation: the visiting order, frame sampling, the static
// translation from mask rays, the mean silhouette area, and choosing among finished starts.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cop/eigen_pose.h"
#include "copvk/cop/cop_run.h"
#include "copvk/cop/initialisations.h"
#include "copvk/engine/error.h"

using namespace copvk;
using cop::SegmentType;

namespace {

cop::Timeline timeline_of(const std::vector<SegmentType>& types) {
  cop::Timeline b;
  std::size_t at = 0;
  for (SegmentType t : types) {
    cop::Segment s;
    s.type = t;
    s.first_index = at;
    s.last_index = at + 9;
    at += 10;
    b.segments.push_back(s);
  }
  return b;
}

}  // namespace

TEST_CASE("COP visits segments in the authors' circle order", "[cop]") {
  using V = std::vector<std::size_t>;
  const auto S = SegmentType::Static, U = SegmentType::Unstable, G = SegmentType::Stable;
  CHECK(cop::visiting_order(timeline_of({S, U, G}), cop::Method::Cop, cop::Order::Circle) ==
        V{0, 1, 2, 1, 0});
  // The longest static segment first (the second here), back to the first, forward, back.
  cop::Timeline b = timeline_of({S, U, S, U, G});
  b.segments[2].last_index += 5;
  CHECK(cop::visiting_order(b, cop::Method::Cop, cop::Order::Circle) ==
        V{2, 1, 0, 1, 2, 3, 4, 3, 2});
  CHECK(cop::visiting_order(b, cop::Method::Cop, cop::Order::Forward) == V{0, 1, 2, 3, 4});
  CHECK(cop::visiting_order(b, cop::Method::Dynamic, cop::Order::Circle) == V{0, 1, 2, 3, 4});
  CHECK(cop::visiting_order(timeline_of({G}), cop::Method::Cop, cop::Order::Circle) == V{0});
}

TEST_CASE("COP samples a segment's valid frames linearly", "[cop]") {
  std::vector<std::size_t> valid;
  for (std::size_t i = 10; i < 110; ++i) valid.push_back(i);
  const auto picked = cop::sample_frames(valid, 30);
  REQUIRE(picked.size() == 30);
  CHECK(picked.front() == 10);
  CHECK(picked.back() == 109);
  CHECK(std::is_sorted(picked.begin(), picked.end()));
  CHECK(std::adjacent_find(picked.begin(), picked.end()) == picked.end());
  CHECK(cop::sample_frames({3, 5, 8}, 30) == std::vector<std::size_t>{3, 5, 8});
  CHECK(cop::sample_frames(valid, 1) == std::vector<std::size_t>{10});
}

TEST_CASE("COP's static translation: where the mask rays meet, else along them", "[cop]") {
  const Eigen::Vector3d point(0.1, -0.2, 0.3);
  cop::Timeline b;
  cop::SegmentInput in;
  for (int i = 0; i < 4; ++i) {
    cop::Frame f;
    f.camera = {640, 480, 500, 500, 320, 240};
    // Cameras 0.6 m from the point, looking at it from different sides.
    const Eigen::Vector3d centre =
        point + 0.6 * Eigen::Vector3d(std::sin(0.4 * i), 0.2, -std::cos(0.4 * i)).normalized();
    Eigen::Matrix3d R;  // camera axes in the world: z towards the point
    R.col(2) = (point - centre).normalized();
    R.col(0) = R.col(2).cross(Eigen::Vector3d::UnitY()).normalized();
    R.col(1) = R.col(2).cross(R.col(0));
    Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
    W.linear() = R;
    W.translation() = centre;
    f.T_world_from_camera = cop::matrix4(W);
    b.frames.push_back(f);
    const Eigen::Vector3d c = W.inverse() * (point + Eigen::Vector3d(0.002 * i, 0, 0));
    in.frames.push_back(std::size_t(i));
    in.mask_centroids.emplace_back(500 * c.x() / c.z() + 320, 500 * c.y() / c.z() + 240);
  }
  CHECK((cop::triangulate_mask_rays(b, in) - point).norm() < 0.01);

  // One camera moved sideways by a millimetre: parallel rays, the fallback.
  for (std::size_t i = 1; i < 4; ++i) {
    Eigen::Isometry3d W = cop::isometry(*b.frames[0].T_world_from_camera);
    W.translation().x() += 0.001 * double(i);
    b.frames[i].T_world_from_camera = cop::matrix4(W);
    in.mask_centroids[i] = in.mask_centroids[0];
  }
  const Eigen::Vector3d fallback = cop::triangulate_mask_rays(b, in);
  const Eigen::Isometry3d W0 = cop::isometry(*b.frames[0].T_world_from_camera);
  CHECK(((W0.inverse() * fallback).z()) == Approx(0.5).epsilon(0.01));

  // With the object's mean silhouette area, the depth at which it covers the largest mask's
  // pixels: 0.004 m^2 as 1,000 px at f = 500 is 500 sqrt(0.004 / 1000) = 1 m away.
  in.mask_pixels = {1000, 500, 500, 500};
  const Eigen::Vector3d sized = cop::triangulate_mask_rays(b, in, 0.004);
  CHECK(((W0.inverse() * sized).z()) == Approx(500 * std::sqrt(0.004 / 1000)).epsilon(0.01));
}

TEST_CASE("COP chooses among the starts that ran to the end", "[cop]") {
  cop::SolvedSegment s;
  s.starts.resize(3);
  s.starts[0].iou = 0.95;  // dropped early, at a half-optimised pose
  s.starts[0].mask = 0.1;
  s.starts[0].dropped = true;
  s.starts[1].iou = 0.90;
  s.starts[1].mask = 0.3;
  s.starts[2].iou = 0.99;
  s.starts[2].mask = 0.05;
  s.starts[2].diverged = true;
  std::string reason;
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 1);
  CHECK(reason == "highest mean IoU (0.900)");
  CHECK(cop::choose_start(s, cop::Select::Mask, reason) == 1);
  CHECK(reason == "lowest E_mask (0.3)");
  s.starts[1].diverged = true;  // only the dropped one is left
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 0);
  s.starts[0].diverged = true;
  CHECK_THROWS_AS(cop::choose_start(s, cop::Select::Iou, reason), Error);
}

TEST_CASE("a convex object's mean silhouette is a quarter of its surface", "[cop]") {
  // Cauchy's formula; 64 view directions sample it to a few per cent.
  const double a = 0.12, b = 0.08, c = 0.05;
  std::vector<float> box;
  for (int i = 0; i < 8; ++i)
    for (double x : {(i & 1) ? a / 2 : -a / 2, (i & 2) ? b / 2 : -b / 2, (i & 4) ? c / 2 : -c / 2})
      box.push_back(float(x));
  const double quarter = 2 * (a * b + b * c + c * a) / 4;
  CHECK(cop::mean_silhouette_area(box) == Approx(quarter).epsilon(0.03));
  CHECK(cop::mean_silhouette_area(std::vector<float>{0, 0, 0, 1, 0, 0}) == 0);  // no area
}

TEST_CASE("COP prefers the steadier start between near-equal fits", "[cop]") {
  cop::SolvedSegment s;
  s.starts.resize(3);
  s.starts[0].iou = 0.970;  // upright: resting face 0
  s.starts[1].iou = 0.971;  // upside down: resting face 2
  s.starts[1].preference = -2;
  s.starts[2].iou = 0.990;
  s.starts[2].preference = -1;
  std::string reason;
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 2);  // clearly better: it wins
  CHECK(reason == "highest mean IoU (0.990)");
  s.starts[2].iou = 0.5;
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 0);  // within 0.01: the preferred
  CHECK(reason == "mean IoU 0.970, within 0.010 of the highest (0.971), from a preferred start");
  s.starts[0].iou = 0.960;  // 0.011 apart: the fit decides
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 1);
  s.starts[0].mask = 0.1001;  // E_mask takes the lowest, whatever the preference
  s.starts[1].mask = 0.1;
  s.starts[2].mask = 0.2;
  CHECK(cop::choose_start(s, cop::Select::Mask, reason) == 1);
}

TEST_CASE("COP prefers the smaller hand correction between near-equal fits", "[cop]") {
  // The HOT3D sample's mouse: the grasp turned 169 degrees fitted at IoU 0.936 with corrections
  // costing 0.106, the true one at 0.932 with 0.045.
  cop::SolvedSegment s;
  s.starts.resize(3);
  s.starts[0].iou = 0.936;
  s.starts[0].hand_prior = 0.106;
  s.starts[1].iou = 0.932;
  s.starts[1].hand_prior = 0.045;
  s.starts[2].iou = 0.930;
  s.starts[2].hand_prior = 0.200;
  std::string reason;
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 1);
  CHECK(reason ==
        "mean IoU 0.932, within 0.010 of the highest (0.936), with a smaller correction of the "
        "hand");
  s.starts[2].preference = 1;  // a propagated start still comes first
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 2);
  s.starts[1].iou = 0.92;  // beyond the tie: the fit decides
  s.starts[2].iou = 0.92;
  CHECK(cop::choose_start(s, cop::Select::Iou, reason) == 0);
}
