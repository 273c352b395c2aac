// Stable-grasp priors: k-means on axis-angle, rotations spread over SO(3), the fallback, and the
// priors file (docs/format.md, "Stable-grasp priors").
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <set>

#include "copvk/optim/solver/grasp_priors.h"
#include "hit/grasp_priors_file.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;
using Eigen::Vector3d;

namespace {

Eigen::Matrix3d rotation(double degrees, const Vector3d& axis) {
  return Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
}

// A deterministic small rotation, up to max_degrees, about an axis that varies with i.
Eigen::Matrix3d jitter(std::size_t i, double max_degrees) {
  const double t = double(i) * 0.6180339887;
  const Vector3d axis(std::cos(7.0 * t), std::sin(7.0 * t), std::cos(3.0 * t) + 0.1);
  return rotation(max_degrees * (t - std::floor(t)), axis);
}

// `count` samples near `r` (within 2 degrees) and near translation t (within 2 mm).
void add_cluster(std::vector<ObjectInHand>& out, const Eigen::Matrix3d& r, const Vector3d& t,
                 std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    out.push_back({jitter(out.size(), 2.0) * r,
                   t + 0.002 * Vector3d(std::sin(double(out.size())), std::cos(double(i)), 0)});
}

double min_pairwise_angle(const std::vector<Eigen::Matrix3d>& rs) {
  double out = M_PI;
  for (std::size_t i = 0; i < rs.size(); ++i)
    for (std::size_t j = i + 1; j < rs.size(); ++j)
      out = std::min(out, rotation_angle(rs[i], rs[j]));
  return out;
}

double degrees(double radians) { return radians * 180 / M_PI; }

}  // namespace

TEST_CASE("priors: k-means on axis-angle recovers known grasps and their sizes", "[priors]") {
  const Eigen::Matrix3d a = rotation(20, {0, 0, 1}), b = rotation(100, {1, 0, 0}),
                        c = rotation(150, {1, 1, 0});
  const Vector3d ta(0.01, 0.02, 0.05), tb(-0.03, 0.0, 0.06), tc(0.0, 0.04, 0.08);
  std::vector<ObjectInHand> samples;
  add_cluster(samples, b, tb, 25);
  add_cluster(samples, a, ta, 40);
  add_cluster(samples, c, tc, 15);
  const auto priors = cluster_grasps(samples, 3);
  REQUIRE(priors.size() == 3);
  CHECK(priors[0].members == 40);
  CHECK(priors[1].members == 25);
  CHECK(priors[2].members == 15);
  CHECK(degrees(rotation_angle(priors[0].pose.rotation, a)) < 1.5);
  CHECK(degrees(rotation_angle(priors[1].pose.rotation, b)) < 1.5);
  CHECK(degrees(rotation_angle(priors[2].pose.rotation, c)) < 1.5);
  CHECK((priors[0].pose.translation - ta).norm() < 0.002);
  CHECK((priors[1].pose.translation - tb).norm() < 0.002);
  CHECK((priors[2].pose.translation - tc).norm() < 0.002);
  for (const GraspPrior& p : priors) {
    CHECK((p.pose.rotation * p.pose.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() <
          1e-12);
    CHECK(p.pose.rotation.determinant() == Approx(1));
  }

  SECTION("fewer distinct rotations than k give fewer priors") {
    std::vector<ObjectInHand> three;
    for (int i = 0; i < 12; ++i) three.push_back({i % 3 == 0 ? a : i % 3 == 1 ? b : c, ta});
    const auto p = cluster_grasps(three, 10);
    REQUIRE(p.size() == 3);
    for (const GraspPrior& g : p) CHECK(g.members == 4);
  }
  SECTION("the same samples give the same priors") {
    const auto again = cluster_grasps(samples, 3);
    REQUIRE(again.size() == priors.size());
    for (std::size_t i = 0; i < priors.size(); ++i) {
      CHECK(again[i].members == priors[i].members);
      CHECK(again[i].pose.rotation == priors[i].pose.rotation);
      CHECK(again[i].pose.translation == priors[i].pose.translation);
    }
  }
  SECTION("k = 10 splits the 80 samples into 10 clusters, largest first") {
    const auto ten = cluster_grasps(samples, 10);
    REQUIRE(ten.size() == 10);
    std::size_t total = 0;
    for (std::size_t i = 0; i < ten.size(); ++i) {
      total += ten[i].members;
      if (i > 0) CHECK(ten[i].members <= ten[i - 1].members);
    }
    CHECK(total == samples.size());
  }
  CHECK(cluster_grasps({}, 10).empty());
}

TEST_CASE("priors: rotations either side of pi about an axis are one cluster", "[priors]") {
  // 175..185 degrees about z: the log map gives ~175 degrees about +z and ~175 about -z, vectors
  // at opposite ends of the ball of radius pi.
  std::vector<ObjectInHand> samples;
  for (int i = 0; i <= 20; ++i) samples.push_back({rotation(175 + 0.5 * i, {0, 0, 1}), {}});
  add_cluster(samples, Eigen::Matrix3d::Identity(), {0, 0, 0.05}, 10);
  const auto priors = cluster_grasps(samples, 2);
  REQUIRE(priors.size() == 2);
  CHECK(priors[0].members == 21);
  CHECK(priors[1].members == 10);
  CHECK(degrees(rotation_angle(priors[0].pose.rotation, rotation(180, {0, 0, 1}))) < 0.5);
  CHECK(degrees(rotation_angle(priors[1].pose.rotation, Eigen::Matrix3d::Identity())) < 1.5);
}

TEST_CASE("priors: so3_spread covers SO(3) evenly", "[priors]") {
  CHECK(so3_spread(0).empty());
  REQUIRE(so3_spread(1).size() == 1);
  const auto ten = so3_spread(10);
  REQUIRE(ten.size() == 10);
  for (const auto& r : ten) {
    CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
    CHECK(r.determinant() == Approx(1));
  }
  const double angle = min_pairwise_angle(ten);
  INFO("minimum pairwise angle of 10: " << angle << " rad");
  CHECK(angle > 2.2);
  // Deterministic.
  CHECK(so3_spread(10) == ten);
  // Four can be pi apart: the identity and the half turns about x, y and z.
  const double four = min_pairwise_angle(so3_spread(4));
  INFO("minimum pairwise angle of 4: " << four << " rad");
  CHECK(four > 3.0);
}

TEST_CASE("priors: the fallback puts the object's centre at the palm centre", "[priors]") {
  const Vector3d object_centre(0.0, 0.01, 0.05), palm(0.08, 0.0, -0.03);
  const auto priors = fallback_grasps(object_centre, palm);
  REQUIRE(priors.size() == 10);
  for (const GraspPrior& p : priors) {
    CHECK(p.members == 0);
    CHECK((p.pose.rotation * object_centre + p.pose.translation - palm).norm() < 1e-12);
  }
  CHECK(min_pairwise_angle({priors[0].pose.rotation, priors[5].pose.rotation}) > 1.9);
}

namespace {

cop::GraspPriors example_priors() {
  cop::GraspPriors p;
  p.hand_frame = "test hand frame";
  p.sets.push_back({"mug",
                    "right",
                    7,
                    {{{rotation(30, {0, 1, 1}), {0.01, 0.02, 0.03}}, 5},
                     {{rotation(170, {1, 0, 0}), {-0.01, 0.0, 0.07}}, 2}}});
  p.sets.push_back({"plate", "left", 3, {{{rotation(-45, {0, 0, 1}), {0, 0, 0.1}}, 3}}});
  return p;
}

const char* const kGood = R"({"copvk_priors": 1, "hand_frame": "h", "priors": [
  {"category": "mug", "hand": "right", "samples": 2,
   "poses": [{"T_hand_from_object": [1,0,0,0, 0,1,0,0, 0,0,1,0.1, 0,0,0,1], "members": 2}]}]})";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("priors file: written priors read back the same", "[priors]") {
  test::TempDir dir;
  const auto written = example_priors();
  const auto file = dir / "priors.json";
  hit::write_grasp_priors(file, written);
  CHECK(dir.entries() == std::vector<std::string>{"priors.json"});
  const auto read = hit::read_grasp_priors(file);
  CHECK(read.hand_frame == written.hand_frame);
  CHECK(read.frame == written.frame);
  CHECK(read.warnings.empty());
  REQUIRE(read.sets.size() == written.sets.size());
  for (std::size_t s = 0; s < read.sets.size(); ++s) {
    CHECK(read.sets[s].category == written.sets[s].category);
    CHECK(read.sets[s].hand == written.sets[s].hand);
    CHECK(read.sets[s].samples == written.sets[s].samples);
    REQUIRE(read.sets[s].poses.size() == written.sets[s].poses.size());
    for (std::size_t i = 0; i < read.sets[s].poses.size(); ++i) {
      const auto& a = read.sets[s].poses[i];
      const auto& b = written.sets[s].poses[i];
      CHECK(a.members == b.members);
      CHECK(a.pose.rotation == b.pose.rotation);
      CHECK(a.pose.translation == b.pose.translation);
    }
  }
  CHECK(hit::grasp_priors_json(written)["copvk_priors"] == 1.1);
  auto in_hand = written;
  in_hand.frame = cop::PriorFrame::Hand;
  CHECK(hit::grasp_priors_json(in_hand)["copvk_priors"] == 1);
  hit::write_grasp_priors(file, in_hand);
  CHECK(hit::read_grasp_priors(file).frame == cop::PriorFrame::Hand);
  const auto mug = cop::find_grasp_priors(read, "mug", "right");
  REQUIRE(mug);
  CHECK(mug->size() == 2);
  CHECK_FALSE(cop::find_grasp_priors(read, "mug", "left"));
  CHECK_FALSE(cop::find_grasp_priors(read, "teapot", "right"));
}

TEST_CASE("priors file: malformed files are rejected, naming the file and the JSON path",
          "[priors]") {
  test::TempDir dir;
  const auto file = dir.write("p.json", kGood);
  CHECK(hit::read_grasp_priors(file).sets.size() == 1);
  // Format 1.0 has no frame: the bundles' hand frames.
  CHECK(hit::read_grasp_priors(file).frame == cop::PriorFrame::Hand);
  dir.write("p.json", with("\"hand_frame\"", "\"frame\": \"palm\", \"hand_frame\""));
  CHECK(hit::read_grasp_priors(file).frame == cop::PriorFrame::Palm);
  const auto rejects = [&](const std::string& content, const std::string& expected) {
    dir.write("p.json", content);
    const std::string message = test::error_message([&] { hit::read_grasp_priors(file); });
    CHECK_THAT(message, Contains(file.string() + ": " + expected));
  };
  rejects("[1, 2]", "expected a JSON object, got an array of 2");
  rejects("{\"copvk_priors\": 1,", "not valid JSON");
  rejects(with("\"copvk_priors\": 1", "\"copvk_priors\": 2"),
          "copvk_priors: format version 2 is not supported");
  rejects(with("\"hand_frame\"", "\"frame\": \"wrist\", \"hand_frame\""),
          "frame: expected \"palm\" or \"hand\", got the string \"wrist\"");
  rejects(with("\"right\"", "\"middle\""),
          "priors[0].hand: expected \"left\" or \"right\", got the string \"middle\"");
  rejects(with("0,1,0,0, 0,0,1", "0,2,0,0, 0,0,1"),
          "priors[0].poses[0].T_hand_from_object: expected a rigid transform");
  rejects(with("\"members\": 2", "\"members\": 1"),
          "priors[0].poses: expected the poses' members to add up to samples (2), got 1");
  rejects(with("\"poses\": [{", "\"posses\": [{"), "priors[0].poses: missing");
  rejects(with("\"samples\": 2", "\"samples\": \"2\""),
          "priors[0].samples: expected an integer, got the string \"2\"");
  rejects(with("\"members\": 2", "\"members\": 0"),
          "priors[0].poses[0].members: expected the "
          "cluster's sample count, >= 1, got 0");
  const std::string entry = std::string(kGood).substr(std::string(kGood).find("{\"category\""));
  rejects(with("]}]}", "]}, " + entry.substr(0, entry.size() - 2) + "]}"),
          "priors[1]: a second entry for category \"mug\", hand right");
  dir.write("p.json", with("\"hand_frame\"", "\"hand_frames\": 1, \"hand_frame\""));
  const auto warned = hit::read_grasp_priors(file);
  REQUIRE(warned.warnings.size() == 1);
  CHECK_THAT(warned.warnings[0], Contains("hand_frames: unknown member"));
}

TEST_CASE("priors file: the shipped EPIC priors load, 9 categories x 2 hands", "[priors]") {
  const auto priors = hit::read_grasp_priors("assets/priors/epic_synth_priors.json");
  CHECK(priors.frame == cop::PriorFrame::Palm);
  CHECK_THAT(priors.hand_frame, Contains("palm"));
  CHECK(priors.warnings.empty());
  std::set<std::string> categories;
  for (const auto& c :
       {"bottle", "bowl", "can", "cup", "glass", "mug", "pan", "plate", "saucepan"}) {
    categories.insert(c);
    for (const auto& hand : {"left", "right"}) {
      INFO(c << " " << hand);
      const auto poses = cop::find_grasp_priors(priors, c, hand);
      REQUIRE(poses);
      CHECK(poses->size() >= 1);
      CHECK(poses->size() <= 10);
      for (const GraspPrior& p : *poses) {
        const Eigen::Matrix3d& r = p.pose.rotation;
        CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
        CHECK(r.determinant() == Approx(1));
        // Held: the object's origin within half a metre of the palm (a pan's, held by the
        // handle, is 0.44 m from the wrist).
        CHECK(p.pose.translation.norm() < 0.5);
      }
    }
  }
  CHECK(priors.sets.size() == categories.size() * 2);
}
