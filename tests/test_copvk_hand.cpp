// copvk's own hand: proportions, skinning, rest frames, mirroring, contact regions, limits and
// the power grasp (its surface: test_copvk_hand_surface.cpp).
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "copvk/engine/error.h"
#include "support/copvk_hand_fixture.h"

using namespace copvk;
using namespace copvk::test;

namespace {

// Bad arguments are copvk::Error of kind InvalidInput, as every library reports them.
auto invalid_input() {
  return Catch::Predicate<copvk::Error>(
      [](const copvk::Error& e) { return e.kind() == copvk::ErrorKind::InvalidInput; },
      "an InvalidInput error");
}

using Vec3 = Eigen::Vector3d;

constexpr std::array<int, 4> kFingerTipRegions = {1, 2, 3, 4};  // index, middle, ring, pinky

Vec3 centroid(std::span<const double> xyz, const std::vector<std::uint32_t>& region) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t v : region) sum += point(xyz, v);
  return sum / double(region.size());
}

bool weighs_on(const SkinWeights& w, std::uint32_t joint) {
  for (int k = 0; k < 4; ++k)
    if (w.joint[k] == joint && w.weight[k] != 0) return true;
  return false;
}

bool on_thumb(const SkinWeights& w) {
  return weighs_on(w, 13) || weighs_on(w, 14) || weighs_on(w, 15);
}

}  // namespace

TEST_CASE("copvk hand: adult proportions", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const Vec3 middle_tip = point(m.rest_vertices, m.tip_vertices[2]);
  CHECK(middle_tip.norm() >= 0.18);
  CHECK(middle_tip.norm() <= 0.19);
  CHECK(std::abs(middle_tip.y()) < 1e-9);  // +x runs from the wrist through the middle finger

  // Across the knuckles: the vertices within 1 cm (along x) of the fingers' MCP joints, thumb
  // left out.
  double mcp_x = 0;
  for (int j : {1, 4, 7, 10}) mcp_x += m.joint_positions[j][0] / 4;
  double lo = 1, hi = -1;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (on_thumb(m.skin[v]) || std::abs(m.rest_vertices[3 * v] - mcp_x) > 0.01) continue;
    lo = std::min(lo, m.rest_vertices[3 * v + 1]);
    hi = std::max(hi, m.rest_vertices[3 * v + 1]);
  }
  CHECK(hi - lo >= 0.075);
  CHECK(hi - lo <= 0.095);

  // The thumb (its MCP to its tip) is shorter than the index (MCP to tip), and on the +y side.
  const Vec3 thumb_tip = point(m.rest_vertices, m.tip_vertices[0]);
  const Vec3 index_tip = point(m.rest_vertices, m.tip_vertices[1]);
  const Vec3 thumb_mcp(m.joint_positions[14].data()), index_mcp(m.joint_positions[1].data());
  CHECK((thumb_tip - thumb_mcp).norm() < (index_tip - index_mcp).norm());
  CHECK(thumb_tip.y() > index_tip.y());
}

TEST_CASE("copvk hand: skinning", "[hand]") {
  const CopvkHandModel& m = right_hand();
  REQUIRE(m.skin.size() == m.vertex_count());
  for (const SkinWeights& w : m.skin) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      CHECK(w.joint[k] < 16);
      CHECK(w.weight[k] >= 0);
      sum += w.weight[k];
    }
    CHECK(std::abs(sum - 1) <= 1e-12);
  }

  const HandMesh rest = rest_mesh(m);
  double worst = 0;
  for (std::size_t i = 0; i < rest.vertices.size(); ++i)
    worst = std::max(worst, std::abs(rest.vertices[i] - m.rest_vertices[i]));
  CHECK(worst <= 1e-12);

  SECTION("posing the middle DIP moves only the vertices it weighs on") {
    std::vector<double> theta(45, 0.0);
    theta[3 * 5 + 1] = 1.0;  // joint 6 flexion
    theta[3 * 5 + 2] = 0.04;
    const HandMesh posed = pose_copvk_hand(m, theta);
    std::size_t moved = 0, moved_without_weight = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const double d = (point(posed.vertices, v) - point(rest.vertices, v)).norm();
      if (weighs_on(m.skin[v], 6)) {
        moved += d > 1e-3;
      } else if (d != 0) {
        ++moved_without_weight;
      }
    }
    CHECK(moved_without_weight == 0);
    CHECK(moved >= 20);
  }

  SECTION("flexing the index MCP curls the index toward the palm") {
    std::vector<double> theta(45, 0.0);
    theta[1] = 1.0;
    const HandMesh posed = pose_copvk_hand(m, theta);
    const Vec3 before = point(rest.vertices, m.tip_vertices[1]);
    const Vec3 after = point(posed.vertices, m.tip_vertices[1]);
    CHECK(after.z() < before.z() - 0.05);
    CHECK(after.x() < before.x());
    // The posed MCP joint frame is the rest frame turned by 1 rad about its own y axis.
    const auto G = copvk_hand_joint_transforms(m, theta);
    const Eigen::Matrix3d F =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.joint_frames[1].data());
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = G[1][4 * r + c];
    const Eigen::Matrix3d expected = F * Eigen::AngleAxisd(1.0, Vec3::UnitY()).toRotationMatrix();
    CHECK((R - expected).norm() < 1e-12);
    CHECK(std::abs(G[1][3] - m.joint_positions[1][0]) < 1e-12);
  }
}

TEST_CASE("copvk hand: rest frames are rotations along the bones", "[hand]") {
  const CopvkHandModel& m = right_hand();
  CHECK(m.parents == std::array<int, 16>{-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14});
  for (int j = 0; j < 16; ++j) {
    const Eigen::Matrix3d F =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.joint_frames[j].data());
    CHECK((F.transpose() * F - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(F.determinant() == Approx(1.0).epsilon(1e-12));
  }
  // Local x points from each joint toward its child (or the tip).
  const std::array<std::pair<int, int>, 10> bones = {
      {{1, 2}, {2, 3}, {4, 5}, {5, 6}, {7, 8}, {8, 9}, {10, 11}, {11, 12}, {13, 14}, {14, 15}}};
  for (auto [j, child] : bones) {
    const Vec3 along = Vec3(m.joint_positions[child].data()) - Vec3(m.joint_positions[j].data());
    const Vec3 x(m.joint_frames[j][0], m.joint_frames[j][3], m.joint_frames[j][6]);
    CHECK(x.dot(along.normalized()) > 0.999);
  }
}

TEST_CASE("copvk hand: the left hand mirrors the right", "[hand]") {
  const CopvkHandModel &r = right_hand(), &l = left_hand();
  REQUIRE(l.rest_vertices.size() == r.rest_vertices.size());
  const std::array<double, 3> mirror = {1, -1, 1};
  for (std::size_t i = 0; i < r.rest_vertices.size(); ++i)
    REQUIRE(l.rest_vertices[i] == mirror[i % 3] * r.rest_vertices[i]);
  for (std::size_t f = 0; f < r.faces.size(); f += 3) {
    REQUIRE(l.faces[f] == r.faces[f]);
    REQUIRE(l.faces[f + 1] == r.faces[f + 2]);
    REQUIRE(l.faces[f + 2] == r.faces[f + 1]);
  }
  CHECK(l.contact_regions == r.contact_regions);

  std::mt19937 rng(5);
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> theta = random_pose(r, rng, 1.0);
    const HandMesh pr = pose_copvk_hand(r, theta), pl = pose_copvk_hand(l, theta);
    double worst = 0;
    for (std::size_t i = 0; i < pr.vertices.size(); ++i)
      worst = std::max(worst, std::abs(pl.vertices[i] - mirror[i % 3] * pr.vertices[i]));
    CHECK(worst <= 1e-12);
    CHECK(signed_volume(pl.vertices, pl.faces) > 0);
    CHECK(signed_volume(pl.vertices, pl.faces) ==
          Approx(signed_volume(pr.vertices, pr.faces)).epsilon(1e-9));
  }

  // The same flexion curls both index fingers toward their palms (-z), and the same positive
  // abduction turns both toward their thumbs (+y right, -y left).
  std::vector<double> theta(45, 0.0);
  theta[2] = 0.3;
  const Vec3 rt = point(pose_copvk_hand(r, theta).vertices, r.tip_vertices[1]);
  const Vec3 lt = point(pose_copvk_hand(l, theta).vertices, l.tip_vertices[1]);
  CHECK(rt.y() > point(r.rest_vertices, r.tip_vertices[1]).y() + 0.01);
  CHECK(lt.y() < point(l.rest_vertices, l.tip_vertices[1]).y() - 0.01);
}

TEST_CASE("copvk hand: contact regions", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const HandMesh rest = rest_mesh(m);
  REQUIRE(rest.contact_regions.size() == 8);
  CHECK(rest.fingertip_regions == 5);
  std::set<std::uint32_t> seen;
  std::size_t listed = 0;
  for (const auto& region : rest.contact_regions) {
    CHECK_FALSE(region.empty());
    for (std::uint32_t v : region) CHECK(v < m.vertex_count());
    seen.insert(region.begin(), region.end());
    listed += region.size();
  }
  CHECK(seen.size() == listed);  // disjoint

  for (int r = 0; r < 5; ++r) {
    INFO("fingertip region " << r);
    const auto& region = rest.contact_regions[r];
    CHECK(region.size() >= 8);
    CHECK(region.size() <= 20);
    const Vec3 tip = point(rest.vertices, m.tip_vertices[r]);
    CHECK((centroid(rest.vertices, region) - tip).norm() < 0.025);
    CHECK(std::count(region.begin(), region.end(), m.tip_vertices[r]) == 1);
  }
  for (int r : kFingerTipRegions) {
    INFO("fingertip region " << r);
    Vec3 mean = Vec3::Zero();
    for (std::uint32_t v : rest.contact_regions[r]) mean += normal(rest, v);
    CHECK(mean.normalized().z() < -0.5);
  }
  // The thumb's pad faces the way its IP flexes it (local -z), toward the index side (-y).
  Vec3 thumb_mean = Vec3::Zero();
  for (std::uint32_t v : rest.contact_regions[0]) thumb_mean += normal(rest, v);
  const Vec3 thumb_flexes_toward(-m.joint_frames[15][2], -m.joint_frames[15][5],
                                 -m.joint_frames[15][8]);
  CHECK(thumb_mean.normalized().dot(thumb_flexes_toward) > 0.5);
  CHECK(thumb_mean.y() < 0);

  for (int r = 5; r < 8; ++r) {
    INFO("palm region " << r);
    const auto& region = rest.contact_regions[r];
    CHECK(region.size() >= 10);
    CHECK(region.size() <= 30);
    for (std::uint32_t v : region) {
      CHECK(m.skin[v].joint[0] == 0);
      CHECK(m.skin[v].weight[0] == 1.0);
      CHECK(normal(rest, v).z() < -0.5);
      CHECK(rest.vertices[3 * v + 2] < -0.005);
    }
  }
}

TEST_CASE("copvk hand: limits, named poses and bad input", "[hand]") {
  const CopvkHandModel& m = right_hand();
  for (int i = 0; i < 45; ++i) {
    CHECK(m.theta_min[i] <= 0);
    CHECK(m.theta_max[i] >= 0);
    CHECK(m.theta_min[i] < m.theta_max[i]);
  }
  // MCP flexion, PIP and DIP ranges (MANO order: index, middle, pinky, ring).
  for (int finger = 0; finger < 4; ++finger) {
    const int mcp = 9 * finger, pip = mcp + 3, dip = mcp + 6;
    CHECK(m.theta_min[mcp + 1] == Approx(-0.35));
    CHECK(m.theta_max[mcp + 1] == Approx(1.6));
    CHECK(m.theta_max[pip + 1] == Approx(1.9));
    CHECK(m.theta_max[dip + 1] == Approx(1.4));
    for (int c : {0, 2}) {
      CHECK(m.theta_max[pip + c] <= 0.05);
      CHECK(m.theta_max[dip + c] <= 0.05);
    }
  }

  std::vector<double> theta(45);
  for (int i = 0; i < 45; ++i)
    theta[i] = i % 3 == 0 ? 5.0 : (i % 3 == 1 ? -5.0 : 0.5 * m.theta_max[i]);
  const std::vector<double> clamped = clamp_to_limits(m, theta);
  for (int i = 0; i < 45; ++i) {
    if (i % 3 == 0) CHECK(clamped[i] == m.theta_max[i]);
    if (i % 3 == 1) CHECK(clamped[i] == m.theta_min[i]);
    if (i % 3 == 2) CHECK(clamped[i] == theta[i]);
  }

  auto within_limits = [&](const std::vector<double>& pose) {
    REQUIRE(pose.size() == 45);
    return clamp_to_limits(m, pose) == pose;
  };
  CHECK(within_limits(copvk_hand_pose_open()));
  for (double closure : {0.0, 0.25, 0.5, 0.75, 1.0})
    CHECK(within_limits(copvk_hand_pose_power_grasp(closure)));
  CHECK(copvk_hand_pose_power_grasp(0.0) == copvk_hand_pose_open());
  CHECK_THROWS_MATCHES(copvk_hand_pose_power_grasp(1.5), copvk::Error, invalid_input());

  CHECK_THROWS_MATCHES(pose_copvk_hand(m, std::vector<double>(44, 0.0)), copvk::Error,
                       invalid_input());
  CHECK_THROWS_MATCHES(pose_copvk_hand(m, std::vector<double>(46, 0.0)), copvk::Error,
                       invalid_input());
  std::vector<double> bad(45, 0.0);
  bad[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_MATCHES(pose_copvk_hand(m, bad), copvk::Error, invalid_input());
  CHECK_THROWS_MATCHES(clamp_to_limits(m, bad), copvk::Error, invalid_input());
  bad[7] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_MATCHES(copvk_hand_joint_transforms(m, bad), copvk::Error, invalid_input());
}

TEST_CASE("copvk hand: the power grasp wraps a 7.5 cm cylinder", "[hand]") {
  // A cylinder along y resting against the distal palm: the fingertip pads lie on its surface
  // and no vertex sinks far into it.
  constexpr double radius = 0.0375;
  const CopvkHandModel& m = right_hand();
  const HandMesh grasp = pose_copvk_hand(m, copvk_hand_pose_power_grasp(1.0));
  const Vec3 palm = centroid(grasp.vertices, grasp.contact_regions[5]);
  const Eigen::Vector2d axis(palm.x(), palm.z() - radius);
  auto depth = [&](const Vec3& p) {
    return radius - (Eigen::Vector2d(p.x(), p.z()) - axis).norm();
  };
  for (int r = 0; r < 5; ++r) {
    INFO("fingertip region " << r);
    CHECK(std::abs(depth(centroid(grasp.vertices, grasp.contact_regions[r]))) < 0.01);
  }
  double deepest = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    deepest = std::max(deepest, depth(point(grasp.vertices, v)));
  CHECK(deepest < 0.008);
  // Open, the pads are well away from it.
  const HandMesh open = pose_copvk_hand(m, copvk_hand_pose_power_grasp(0.0));
  CHECK(-depth(centroid(open.vertices, open.contact_regions[2])) > 0.03);
}
