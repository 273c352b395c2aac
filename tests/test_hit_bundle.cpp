// HIT bundle loading (docs/format.md): a valid bundle written as an independent tool would,
// with its optional parts, conventions and cancellation (broken ones: test_hit_bundle_errors.cpp).
#include <catch2/catch.hpp>

#include "hit/bundle.h"
#include "support/files.h"
#include "support/hit_fixture.h"

using namespace copvk;
using Catch::Matchers::Contains;
using nlohmann::json;
using test::HitFixture;
using test::TempDir;

TEST_CASE("HIT bundle: a valid bundle loads with everything it names", "[hit]") {
  TempDir dir;
  HitFixture fixture(dir.path());
  const hit::Bundle b = hit::load_bundle(dir.path());
  CHECK(b.name == "fixture");
  CHECK(b.warnings.empty());
  CHECK(b.object.category == "mug");
  CHECK(b.object.metres_per_unit == 1.0);
  CHECK(b.camera.width == HitFixture::kWidth);
  CHECK(b.camera.fx == 60);
  REQUIRE(b.frames.size() == HitFixture::kFrames);
  CHECK(b.frames[0].number == 100);
  CHECK(b.frames[3].occluder_masks.size() == 1);
  for (const auto& f : b.frames) {
    CHECK(f.object_visible);
    REQUIRE(f.T_world_from_camera);
  }
  CHECK((*b.frames[5].T_world_from_camera)[3] == Approx(0.05));
  REQUIRE(b.hands.count("left"));
  const hit::HandTrack& left = b.hands.at("left");
  CHECK(left.vertex_count == HitFixture::kHandVertices);
  CHECK(left.topology.contact_regions.size() == 8);
  CHECK(left.topology.fingertip_regions == 5);
  CHECK(left.vertices.size() == std::size_t(HitFixture::kFrames) * HitFixture::kHandVertices * 3);
  CHECK_FALSE(left.T_camera_from_hand[2]);  // the NaN frame: not detected
  CHECK(left.T_camera_from_hand[3]);
  REQUIRE(b.segments.size() == 3);
  CHECK(b.segments[1].type == hit::SegmentType::Stable);
  CHECK(b.segments[1].hand == "left");
  CHECK(b.segments[1].first_index == 1);
  CHECK(b.segments[1].last_index == 4);
  REQUIRE(b.ground_truth);
  CHECK(b.ground_truth->T_world_from_object.size() == HitFixture::kFrames);
  // The hit.json path works as well as the directory.
  CHECK(hit::load_bundle(dir / "hit.json").frames.size() == HitFixture::kFrames);
}

TEST_CASE("HIT bundle: optional parts, per-frame cameras, symmetries and warnings", "[hit]") {
  TempDir dir;
  HitFixture fixture(dir.path());
  auto& d = fixture.doc;
  d["object"]["mesh_units"] = "mm";
  d["object"]["symmetry"] = {
      {"symmetries_discrete", {{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}},
      {"symmetries_continuous", {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}}}};
  d["frames"][1]["camera"] = {{"width", 64}, {"height", 48}, {"fx", 70},
                              {"fy", 70},    {"cx", 31},     {"cy", 23}};
  d["frames"][0].erase("T_world_from_camera");
  d["segments"][0]["type"] = "unstable";  // no static segment: camera poses become optional
  d["segments"][0]["hand"] = "left";
  d["frames"][0]["colour"] = "red";
  d["segments"][2]["first"] = 105;  // frame 104 now ends one segment, 105 starts the next
  d.erase("ground_truth");
  fixture.write_json();
  const hit::Bundle b = hit::load_bundle(dir.path());
  CHECK(b.object.metres_per_unit == 0.001);
  CHECK(b.object.symmetry.discrete.size() == 1);
  CHECK(b.object.symmetry.continuous.size() == 1);
  CHECK(b.frames[1].camera.fx == 70);
  CHECK(b.frames[2].camera.fx == 60);
  CHECK_FALSE(b.frames[0].T_world_from_camera);
  CHECK_FALSE(b.ground_truth);
  REQUIRE(b.warnings.size() == 1);
  CHECK_THAT(b.warnings[0], Contains("frames[0].colour") && Contains("unknown member"));
}

TEST_CASE("HIT bundle: the world's and the object's up", "[hit]") {
  TempDir dir;
  HitFixture fixture(dir.path());
  fixture.doc["world"]["up"] = {0, 2, 0};
  fixture.doc["object"]["up"] = {0, 0, -3};
  fixture.write_json();
  hit::Bundle b = hit::load_bundle(dir.path());
  REQUIRE(b.world_up);
  CHECK((*b.world_up == std::array<double, 3>{0, 1, 0}));  // normalised
  REQUIRE(b.object.up);
  CHECK((*b.object.up == std::array<double, 3>{0, 0, -1}));
  CHECK(b.warnings.empty());
  // Not declared: +z assumed, and said, where a static segment needs it.
  fixture.doc.erase("world");
  fixture.write_json();
  b = hit::load_bundle(dir.path());
  CHECK_FALSE(b.world_up);
  CHECK((hit::world_up_or_z(b) == std::array<double, 3>{0, 0, 1}));
  REQUIRE(b.warnings.size() == 1);
  CHECK_THAT(b.warnings[0], Contains("world.up is not declared") && Contains("+z"));
  for (auto& s : fixture.doc["segments"])
    if (s["type"] == "static") {
      s["type"] = "unstable";
      s["hand"] = "left";
    }
  fixture.write_json();
  CHECK(hit::load_bundle(dir.path()).warnings.empty());  // no static segment: nothing assumed
}

TEST_CASE("hit bundle: a long load can be stopped between files", "[hit]") {
  TempDir dir;
  HitFixture fixture(dir.path());
  struct Stop {};
  int polls = 0;
  hit::LoadOptions options;
  options.poll = [&] {
    if (++polls == 5) throw Stop{};
  };
  CHECK_THROWS_AS(hit::load_bundle(dir.path(), options), Stop);
  CHECK(polls == 5);
  // Unstopped, it polls before every frame and every file it names.
  polls = -1000;
  const hit::Bundle bundle = hit::load_bundle(dir.path(), options);
  CHECK(polls + 1000 >= int(bundle.frames.size() + bundle.files.size()));
  int digest_polls = 0;
  hit::bundle_sha256(bundle, [&] { ++digest_polls; });
  CHECK(digest_polls == int(bundle.files.size()));
}
