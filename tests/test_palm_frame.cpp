// The palm frame (copvk/optim/hands/palm_frame.h): defined by the hand's surface, so the same hand
// in another model's wrist convention, sampled by another mesh, or with its fingers closed gives
// (nearly) the same frame, and stable-grasp priors in it start the same object pose whichever
// convention the segment's hand comes in.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>

#include "copvk/cop/initialisations.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/hands/copvk_hand.h"
#include "copvk/optim/hands/palm_frame.h"
#include "copvk/optim/solver/grasp_priors.h"

using namespace copvk;

namespace {

struct Contacts {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> offsets;
  std::uint32_t fingertips = 5;

  std::optional<Eigen::Isometry3d> palm() const {
    return palm_frame(positions, normals, offsets, fingertips);
  }
};

Contacts contacts_of(const std::vector<double>& vertices, const std::vector<float>& normals,
                     const std::vector<std::vector<std::uint32_t>>& regions,
                     const Eigen::Isometry3d& into = Eigen::Isometry3d::Identity()) {
  Contacts c;
  c.offsets.push_back(0);
  for (const auto& region : regions) {
    for (std::uint32_t v : region) {
      const Eigen::Vector3d p =
          into * Eigen::Vector3d(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]);
      const Eigen::Vector3d n =
          into.linear() * Eigen::Vector3d(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      for (int k = 0; k < 3; ++k) {
        c.positions.push_back(float(p[k]));
        c.normals.push_back(float(n[k]));
      }
    }
    c.offsets.push_back(std::uint32_t(c.positions.size() / 3));
  }
  return c;
}

Contacts contacts_of(const HandMesh& hand,
                     const Eigen::Isometry3d& into = Eigen::Isometry3d::Identity()) {
  return contacts_of(hand.vertices, hand.normals, hand.contact_regions, into);
}

const CopvkHandModel& right_hand() {
  static const CopvkHandModel model = make_copvk_hand(HandSide::Right);
  return model;
}

// Another model's wrist convention: origin 3 cm up the forearm, axes turned.
Eigen::Isometry3d other_wrist() {
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.linear() = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).matrix();
  W.translation() = Eigen::Vector3d(-0.03, 0.012, 0.051);
  return W;
}

double degrees_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return rotation_angle(a, b) * 180 / std::numbers::pi;
}

// Each triangle split in four at its edges' midpoints: the same surface, other vertices. A
// region takes the midpoints of its own edges.
HandMesh subdivided(const HandMesh& hand) {
  HandMesh out;
  out.vertices = hand.vertices;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    const std::uint32_t m = std::uint32_t(out.vertices.size() / 3);
    for (int k = 0; k < 3; ++k)
      out.vertices.push_back((hand.vertices[3 * a + k] + hand.vertices[3 * b + k]) / 2);
    midpoints.emplace(key, m);
    return m;
  };
  for (std::size_t f = 0; f < hand.faces.size(); f += 3) {
    const std::uint32_t a = hand.faces[f], b = hand.faces[f + 1], c = hand.faces[f + 2];
    const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    for (std::uint32_t v : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) out.faces.push_back(v);
  }
  std::vector<float> vertices(out.vertices.begin(), out.vertices.end());
  out.normals = angle_weighted_normals(vertices, out.faces);
  for (const auto& region : hand.contact_regions) {
    std::vector<std::uint32_t> r = region;
    std::vector<bool> in(hand.vertices.size() / 3, false);
    for (std::uint32_t v : region) in[v] = true;
    for (const auto& [edge, m] : midpoints)
      if (in[edge.first] && in[edge.second]) r.push_back(m);
    out.contact_regions.push_back(r);
  }
  return out;
}

}  // namespace

TEST_CASE("palm frame: another wrist convention moves it with the hand, exactly", "[palm]") {
  const HandMesh hand = pose_copvk_hand(right_hand(), copvk_hand_pose_power_grasp(0.8));
  const auto a = contacts_of(hand).palm();
  const auto b = contacts_of(hand, other_wrist()).palm();
  REQUIRE(a);
  REQUIRE(b);
  CHECK(b->isApprox(other_wrist() * *a, 1e-5));
  // copvk's hand: palm normal -z, fingers along +x, thumb on +y (copvk_hand.h).
  CHECK(a->linear().col(2).dot(Eigen::Vector3d(0, 0, -1)) > 0.9);
  CHECK(a->linear().col(0).dot(Eigen::Vector3d(1, 0, 0)) > 0.9);
  CHECK(a->translation().x() > 0.02);  // ahead of the wrist joint
}

TEST_CASE("palm frame: the same surface meshed otherwise, or the fingers closed, moves it little",
          "[palm]") {
  const HandMesh open = pose_copvk_hand(right_hand(), copvk_hand_pose_open());
  const HandMesh closed = pose_copvk_hand(right_hand(), copvk_hand_pose_power_grasp(1.0));
  const auto a = contacts_of(open).palm(), c = contacts_of(closed).palm(),
             fine = contacts_of(subdivided(closed)).palm();
  REQUIRE(a);
  REQUIRE(c);
  REQUIRE(fine);
  const double remeshed_deg = degrees_between(c->linear(), fine->linear()),
               remeshed_mm = 1000 * (c->translation() - fine->translation()).norm(),
               closed_deg = degrees_between(a->linear(), c->linear()),
               closed_mm = 1000 * (a->translation() - c->translation()).norm();
  INFO("remeshed: " << remeshed_deg << " deg, " << remeshed_mm
                    << " mm; open to closed: " << closed_deg << " deg, " << closed_mm << " mm");
  CHECK(remeshed_deg < 1.0);
  CHECK(remeshed_mm < 1.0);
  // Closing the fingers turns the fingertips' direction in the palm's plane (6.3 degrees from
  // the open pose to a full power grasp); the palm itself stays.
  CHECK(closed_deg < 8.0);
  CHECK(closed_mm < 1.0);
}

TEST_CASE("palm frame: regions that cannot define one say so", "[palm]") {
  const HandMesh hand = pose_copvk_hand(right_hand(), copvk_hand_pose_open());
  Contacts c = contacts_of(hand);
  c.fingertips = std::uint32_t(c.offsets.size() - 1);  // no palm region
  CHECK_FALSE(c.palm());
  c.fingertips = 0;
  CHECK_FALSE(c.palm());
  Contacts empty = contacts_of(hand);
  empty.offsets[2] = empty.offsets[1];  // region 1 empty
  CHECK_FALSE(empty.palm());
}

TEST_CASE("priors: a palm-frame prior starts the same object pose in any wrist convention",
          "[palm][priors]") {
  const HandMesh hand = pose_copvk_hand(right_hand(), copvk_hand_pose_power_grasp(0.8));
  cop::GraspPriors priors;
  priors.frame = cop::PriorFrame::Palm;
  GraspPrior prior;
  prior.pose.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).matrix();
  prior.pose.translation = Eigen::Vector3d(0.01, -0.005, 0.045);
  prior.members = 1;
  priors.sets.push_back({"mug", "right", 1, {prior}});
  // The same hand over two frames, in copvk's wrist frame and in another model's.
  const auto segment = [&](const Eigen::Isometry3d& into) {
    cop::SegmentInput in;
    const Contacts c = contacts_of(hand, into);
    HandContacts h;
    h.frames = 2;
    h.region_offsets = c.offsets;
    for (int t = 0; t < 2; ++t) {
      h.positions.insert(h.positions.end(), c.positions.begin(), c.positions.end());
      h.normals.insert(h.normals.end(), c.normals.begin(), c.normals.end());
    }
    in.energies.hand = h;
    return in;
  };
  const Eigen::Vector3d centre(0, 0, 0.05);
  const auto a = cop::stable_starts(&priors, "mug", "right", segment(Eigen::Isometry3d::Identity()),
                                    centre, 1.0, 10);
  const auto b =
      cop::stable_starts(&priors, "mug", "right", segment(other_wrist()), centre, 1.0, 10);
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  CHECK(a[0].source == "prior 0");
  // T_B_from_object = W T_A_from_object: the object sits in the same place on the hand.
  CHECK((other_wrist() * a[0].T_frame_from_object).isApprox(b[0].T_frame_from_object, 1e-5));
  // A file in the hand frame is used as it stands.
  priors.frame = cop::PriorFrame::Hand;
  const auto raw =
      cop::stable_starts(&priors, "mug", "right", segment(other_wrist()), centre, 1.0, 10);
  CHECK(raw[0].T_frame_from_object.linear().isApprox(prior.pose.rotation, 1e-12));
  CHECK(raw[0].T_frame_from_object.translation().isApprox(prior.pose.translation, 1e-12));
}
