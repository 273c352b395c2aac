// The WebXR generic hand: the W3C input profiles' skinned glTF hands loaded, posed and given
// contact regions, checked on the real files in ../shared/data/hands.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>

#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/hands/palm_frame.h"
#include "copvk/optim/hands/webxr_hand.h"
#include "io/webxr_hand_io.h"
#include "shared_data.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

const std::filesystem::path kHands = kSharedData / "hands/webxr-generic-hand";

constexpr std::array<double, 16> kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Eigen::Vector3d point(const std::vector<double>& xyz, std::size_t v) {
  return {xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
}

Eigen::Vector3d joint(const WebXrHandModel& m, int j) {
  return {m.rest[std::size_t(j)][3], m.rest[std::size_t(j)][7], m.rest[std::size_t(j)][11]};
}

Eigen::Vector3d centroid(const std::vector<double>& xyz, const std::vector<std::uint32_t>& region) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::uint32_t v : region) c += point(xyz, v);
  return c / double(region.size());
}

// The palm frame (copvk/optim/hands/palm_frame.h) of posed vertices with the model's regions.
std::optional<Eigen::Isometry3d> palm_of(const WebXrHandModel& m, const std::vector<double>& xyz,
                                         bool right_hand) {
  const std::vector<float> vf(xyz.begin(), xyz.end());
  const std::vector<float> all_normals =
      angle_weighted_normals(vf, webxr_hand_triangles(m, right_hand));
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> offsets = {0};
  for (const auto& region : webxr_contact_regions(m)) {
    for (std::uint32_t v : region)
      for (int i = 0; i < 3; ++i) {
        positions.push_back(vf[3 * v + i]);
        normals.push_back(all_normals[3 * v + i]);
      }
    offsets.push_back(std::uint32_t(positions.size() / 3));
  }
  return palm_frame(positions, normals, offsets, 5);
}

}  // namespace

TEST_CASE("WebXR hand: the generic hands load whole, each its side, at rest as skinned",
          "[data][webxr]") {
  if (!shared_data_available()) return;
  for (const char* side : {"left", "right"}) {
    INFO(side);
    const WebXrHandModel m = io::load_webxr_hand(kHands / (std::string(side) + ".glb"));
    // 1,360 glTF vertices, split at texture seams, weld into 1,159.
    CHECK(m.vertex_count() == 1159);
    CHECK(m.mesh_triangles.size() == 6942);
    CHECK(m.right_hand == (std::string(side) == "right"));
    for (const auto& w : m.skin_weights)
      REQUIRE(w[0] + w[1] + w[2] + w[3] == Approx(1.0).margin(1e-9));
    // Zero angles leave every joint at rest: the skin gives back the bind pose.
    const std::vector<double> rest =
        pose_webxr_hand(m, std::vector<double>(20, 0.0), kIdentity, m.right_hand);
    double moved = 0;
    for (std::size_t i = 0; i < rest.size(); ++i)
      moved = std::max(moved, std::abs(rest[i] - m.mesh_vertices[i]));
    CHECK(moved < 1e-6);
    // A hand's size: the middle fingertip 15-22 cm from the wrist.
    const double length = (joint(m, 14) - joint(m, 0)).norm();
    CHECK(length > 0.15);
    CHECK(length < 0.22);
  }
}

TEST_CASE("WebXR hand: a finger flexes toward the palm and moves nothing else", "[data][webxr]") {
  if (!shared_data_available()) return;
  const WebXrHandModel m = io::load_webxr_hand(kHands / "right.glb");
  std::vector<double> angles(20, 0.0);
  angles[4] = 1.0;  // index knuckle
  angles[6] = 1.2;  // and its middle joint
  const std::vector<double> rest =
      pose_webxr_hand(m, std::vector<double>(20, 0.0), kIdentity, true);
  const std::vector<double> bent = pose_webxr_hand(m, angles, kIdentity, true);
  double others = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const bool bound_to_index = std::any_of(m.skin_joints[v].begin(), m.skin_joints[v].end(),
                                            [&](std::uint32_t j) { return j >= 6 && j <= 9; });
    if (!bound_to_index) others = std::max(others, (point(bent, v) - point(rest, v)).norm());
  }
  CHECK(others < 1e-9);
  // The pad goes the way the palm faces: along the palm frame's normal, and toward the thumb's
  // pad no farther from the palm.
  const auto palm = palm_of(m, rest, true);
  REQUIRE(palm);
  const auto regions = webxr_contact_regions(m);
  const Eigen::Vector3d before = palm->inverse() * centroid(rest, regions[1]),
                        after = palm->inverse() * centroid(bent, regions[1]);
  INFO("index pad in the palm frame: " << before.transpose() << " -> " << after.transpose());
  CHECK(after.z() - before.z() > 0.04);
  CHECK(after.x() < before.x() - 0.03);
}

TEST_CASE("WebXR hand: contact regions cover the pads and the palm, its frame the hand's",
          "[data][webxr]") {
  if (!shared_data_available()) return;
  for (const char* side : {"left", "right"}) {
    INFO(side);
    const WebXrHandModel m = io::load_webxr_hand(kHands / (std::string(side) + ".glb"));
    const auto regions = webxr_contact_regions(m);
    REQUIRE(regions.size() == 8);
    for (const auto& r : regions) CHECK(r.size() >= 5);
    const std::vector<double> rest =
        pose_webxr_hand(m, std::vector<double>(20, 0.0), kIdentity, m.right_hand);
    // Each pad within 2 cm of its digit's tip; the palm areas nearer the wrist than the pads.
    for (int d = 0; d < 5; ++d) {
      const int tip = d == 0 ? 4 : 5 * d + 4;
      INFO("digit " << d);
      CHECK((centroid(rest, regions[std::size_t(d)]) - joint(m, tip)).norm() < 0.02);
    }
    for (std::size_t r = 5; r < 8; ++r)
      CHECK((centroid(rest, regions[r]) - joint(m, 0)).norm() < 0.09);
    const auto palm = palm_of(m, rest, m.right_hand);
    REQUIRE(palm);
    const Eigen::Vector3d toward_middle = (joint(m, 11) - joint(m, 0)).normalized();
    CHECK(palm->linear().col(0).dot(toward_middle) > 0.8);
    // WebXR's joints have +y on the back of the hand: the palm's normal is their -y.
    const Eigen::Vector3d dorsal(m.rest[0][1], m.rest[0][5], m.rest[0][9]);
    CHECK(palm->linear().col(2).dot(dorsal) < -0.8);
  }
}

TEST_CASE("WebXR hand: files that are no WebXR hand are refused by name", "[webxr]") {
  copvk::test::TempDir dir;
  // A glTF with a mesh but no skin.
  dir.write("plain.gltf", R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})");
  CHECK_THROWS_WITH(io::load_webxr_hand(dir / "plain.gltf"),
                    Contains("plain.gltf") && Contains("no skinned mesh"));
  dir.write("skinned.gltf", R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "skins": [{"joints": [1]}],
    "nodes": [{"mesh": 0, "skin": 0}, {"name": "wrist"}], "scenes": [{"nodes": [0, 1]}]})");
  CHECK_THROWS_WITH(io::load_webxr_hand(dir / "skinned.gltf"),
                    Contains("skinned.gltf") && Contains("thumb-metacarpal"));
}
