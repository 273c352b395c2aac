// HIT bundle validation (docs/format.md): a corpus of broken bundles, each rejected with the
// file, the JSON path and what was expected; hostile files and paths leading outside the bundle.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "hit/bundle.h"
#include "io/image_io.h"
#include "io/npy.h"
#include "support/files.h"
#include "support/hit_fixture.h"

using namespace copvk;
using Catch::Matchers::Contains;
using nlohmann::json;
using test::error_message;
using test::HitFixture;
using test::TempDir;

namespace {

// The validation message for the fixture after `breakage`.
std::string problems_after(const std::function<void(HitFixture&)>& breakage) {
  TempDir dir;
  HitFixture fixture(dir.path());
  breakage(fixture);
  fixture.write_json();
  return error_message([&] { hit::load_bundle(dir.path()); });
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

std::vector<double> scaled_rotation() { return {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

}  // namespace

TEST_CASE("HIT bundle: broken bundles name the file, the JSON path and what was expected",
          "[hit][errors]") {
  struct Case {
    const char* what;
    std::function<void(HitFixture&)> breakage;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"unknown major version",
       [](HitFixture& f) { f.doc["copvk_hit"] = 2; },
       {"hit.json: copvk_hit: format version 2 is not supported", "reads version 1"}},
      {"missing name", [](HitFixture& f) { f.doc.erase("name"); }, {"hit.json: name: missing"}},
      {"zero world up",
       [](HitFixture& f) {
         f.doc["world"]["up"] = {0, 0, 0};
       },
       {"hit.json: world.up: expected a non-zero direction"}},
      {"short object up",
       [](HitFixture& f) {
         f.doc["object"]["up"] = {0, 1};
       },
       {"hit.json: object.up"}},
      {"world not an object",
       [](HitFixture& f) { f.doc["world"] = 3; },
       {"hit.json: world: expected an object"}},
      {"zero focal length",
       [](HitFixture& f) { f.doc["camera"]["fx"] = 0; },
       {"camera.fx: expected a focal length > 0 pixels"}},
      {"string width",
       [](HitFixture& f) { f.doc["camera"]["width"] = "64"; },
       {"camera.width: expected an integer, got the string \"64\""}},
      {"frames out of order",
       [](HitFixture& f) { f.doc["frames"][2]["frame"] = 101; },
       {"frames[2].frame: expected frame numbers to increase strictly; 101 follows 101"}},
      {"a frame number beyond 2^63, which would wrap to a negative one",
       [](HitFixture& f) { f.doc["frames"][2]["frame"] = std::uint64_t(9223372036854775908ull); },
       {"frames[2].frame: expected an integer below 2^63, got 9223372036854775908"}},
      {"a camera width of 2^64 - 1",
       [](HitFixture& f) { f.doc["camera"]["width"] = std::uint64_t(-1); },
       {"camera.width: expected an integer below 2^63, got 18446744073709551615"}},
      {"a focal length that is 0 as the renderer's float",
       [](HitFixture& f) { f.doc["camera"]["fx"] = 1e-300; },
       {"camera.fx: expected a focal length > 0 pixels within a float's range, got 1e-300"}},
      {"a translation beyond a float",
       [](HitFixture& f) { f.doc["frames"][1]["T_world_from_camera"][3] = 1e300; },
       {"frames[1].T_world_from_camera: expected a rigid transform", "beyond a float's range"}},
      {"missing mask file",
       [](HitFixture& f) { f.doc["frames"][4]["object_mask"] = "masks/nope.png"; },
       {"frames[4].object_mask: names", "nope.png, which does not exist"}},
      {"mask of the wrong size",
       [](HitFixture& f) {
         io::write_gray_image(f.dir / "masks/102.png", 32, 48, std::vector<float>(32 * 48, 1.0f));
       },
       {"frames[2].object_mask", "102.png: is 32x48; expected the camera's 64x48"}},
      {"frame image of the wrong size, found before any optimisation",
       [](HitFixture& f) {
         io::write_gray_image(f.dir / "masks/frame1.png", 30, 48, std::vector<float>(30 * 48));
         f.doc["frames"][1]["image"] = "masks/frame1.png";
       },
       {"frames[1].image", "frame1.png: is 30x48; expected the camera's 64x48"}},
      {"occluder of the wrong size",
       [](HitFixture& f) {
         f.doc["frames"][3]["camera"] = {{"width", 80}, {"height", 48}, {"fx", 60},
                                         {"fy", 60},    {"cx", 32},     {"cy", 24}};
       },
       {"frames[3].object_mask", "frames[3].occluder_masks[0]", "expected the camera's 80x48"}},
      {"camera pose with 12 numbers",
       [](HitFixture& f) {
         f.doc["frames"][1]["T_world_from_camera"] = std::vector<double>(12, 0.0);
       },
       {"frames[1].T_world_from_camera: expected 16 numbers, got an array of 12"}},
      {"scaled camera pose",
       [](HitFixture& f) { f.doc["frames"][0]["T_world_from_camera"] = scaled_rotation(); },
       {"frames[0].T_world_from_camera: expected a rigid transform", "not orthonormal"}},
      {"camera pose with a bad last row",
       [](HitFixture& f) { f.doc["frames"][0]["T_world_from_camera"][14] = 1; },
       {"frames[0].T_world_from_camera", "last row is not 0 0 0 1"}},
      {"static timeline without camera poses",
       [](HitFixture& f) { f.doc["frames"][3].erase("T_world_from_camera"); },
       {"hit.json: frames: the timeline has static segments, so every frame needs "
        "T_world_from_camera; 1 lack it, first frame 103"}},
      {"ground-truth hand with another vertex count",
       [](HitFixture& f) {
         io::write_npy(f.dir / "gt_left.npy", {6, 9, 3}, std::vector<double>(162, 0.0));
         f.doc["ground_truth"]["hands"] = {{"left", {{"vertices", "gt_left.npy"}}}};
       },
       {"gt_left.npy: has 9 vertices per frame; hands.left has 10"}},
      {"ground-truth contacts out of range and short",
       [](HitFixture& f) {
         io::write_npy(f.dir / "gt_left.npy", {6, 10, 3}, std::vector<double>(180, 0.0));
         write_text(f.dir / "gt_contacts.json", R"({"frames": [[0], [1], [2], [3], [4], [10]]})");
         write_text(f.dir / "gt_short.json", R"({"frames": [[0]]})");
         f.doc["ground_truth"]["hands"] = {
             {"left", {{"vertices", "gt_left.npy"}, {"contacts", "gt_contacts.json"}}},
             {"right", {{"vertices", "gt_left.npy"}, {"contacts", "gt_short.json"}}}};
       },
       {"gt_contacts.json: frames[5]: expected a list of vertex indices below 10",
        "gt_short.json: frames: expected an array of 6 lists of hand vertex indices"}},
      {"hand vertices for the wrong number of frames",
       [](HitFixture& f) {
         io::write_npy(f.dir / "left_vertices.npy", {5, 10, 3}, std::vector<double>(150, 0.0));
       },
       {"left_vertices.npy: shape (5, 10, 3); expected (F, V, 3) with F = 6 frames (named by "
        "hands.left.vertices"}},
      {"hand transforms that are not rigid",
       [](HitFixture& f) {
         std::vector<double> T;
         for (int t = 0; t < 6; ++t) {
           const auto m = t == 4 ? scaled_rotation() : std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0,
                                                                           0, 0, 1, 0, 0, 0, 0, 1};
           T.insert(T.end(), m.begin(), m.end());
         }
         io::write_npy(f.dir / "left_T.npy", {6, 4, 4}, T);
       },
       {"left_T.npy: [4]: frame 104: expected a rigid transform or all NaN"}},
      {"finite vertices missing where the hand is detected",
       [](HitFixture& f) {
         auto v = io::read_npy(f.dir / "left_vertices.npy");
         v.values[3 * 10 * 3 + 4] = std::nan("");
         io::write_npy(f.dir / "left_vertices.npy", v.shape, v.values);
       },
       {"left_vertices.npy: [3]: frame 103 has a detected hand", "non-finite vertices"}},
      {"topology index out of range",
       [](HitFixture& f) {
         json t = json::parse(test::read_file(f.dir / "hand_topology.json"));
         t["contact_regions"][7].push_back(10);
         std::ofstream(f.dir / "hand_topology.json") << t.dump();
       },
       {"hand_topology.json: uses vertex index 10; the hand has 10 vertices"}},
      {"topology with more fingertips than regions",
       [](HitFixture& f) {
         json t = json::parse(test::read_file(f.dir / "hand_topology.json"));
         t["fingertip_regions"] = 9;
         std::ofstream(f.dir / "hand_topology.json") << t.dump();
       },
       {"hand_topology.json: fingertip_regions: expected 0 to 8 (the number of contact regions), "
        "got 9"}},
      {"topology face with two indices",
       [](HitFixture& f) {
         json t = json::parse(test::read_file(f.dir / "hand_topology.json"));
         t["faces"][2] = {1, 2};
         std::ofstream(f.dir / "hand_topology.json") << t.dump();
       },
       {"hand_topology.json: faces[2]: expected 3 vertex indices, got an array of 2"}},
      {"topology that is not JSON",
       [](HitFixture& f) { std::ofstream(f.dir / "hand_topology.json") << "{\"faces\": ["; },
       {"hand_topology.json: not valid JSON"}},
      {"unknown segment type",
       [](HitFixture& f) { f.doc["segments"][1]["type"] = "grasp"; },
       {"segments[1].type: expected \"static\", \"unstable\" or \"stable\", got \"grasp\""}},
      {"segment frame not in frames",
       [](HitFixture& f) { f.doc["segments"][2]["last"] = 106; },
       {"segments[2].last: frame 106 is not in frames"}},
      {"inverted segment",
       [](HitFixture& f) {
         f.doc["segments"][2]["first"] = 105;
         f.doc["segments"][2]["last"] = 104;
       },
       {"segments[2]: first 105 is after last 104"}},
      {"overlapping segments",
       [](HitFixture& f) { f.doc["segments"][2]["first"] = 103; },
       {"segments[2]: starts at frame 103, before the previous segment ends (104)"}},
      {"stable segment without a hand",
       [](HitFixture& f) { f.doc["segments"][1]["hand"] = nullptr; },
       {"segments[1].hand: a stable segment needs its hand"}},
      {"segment naming a hand the bundle lacks",
       [](HitFixture& f) { f.doc["segments"][2]["hand"] = "right"; },
       {"segments[2].hand: names the right hand, which hands does not have"}},
      {"static segment with a hand",
       [](HitFixture& f) { f.doc["segments"][0]["hand"] = "left"; },
       {"segments[0].hand: a static segment has no hand"}},
      {"hand segment with nothing to fit",
       [](HitFixture& f) {
         for (int t : {4, 5})
           io::write_gray_image(f.dir / ("masks/" + std::to_string(100 + t) + ".png"), 64, 48,
                                std::vector<float>(64 * 48, 0.0f));
       },
       {"segments[2]: no frame of this unstable segment has both a non-empty object mask and a "
        "detected left hand"}},
      {"mesh units in inches",
       [](HitFixture& f) { f.doc["object"]["mesh_units"] = "inch"; },
       {"object.mesh_units: expected \"m\", \"cm\" or \"mm\", got \"inch\""}},
      {"unreadable mesh",
       [](HitFixture& f) { std::ofstream(f.dir / "object.obj") << "f 1 2 3\n"; },
       {"object.mesh", "object.obj"}},
      {"zero symmetry axis",
       [](HitFixture& f) {
         f.doc["object"]["symmetry"] = {{"symmetries_continuous", {{{"axis", {0, 0, 0}}}}}};
       },
       {"object.symmetry.symmetries_continuous[0].axis: expected a non-zero axis"}},
      {"ground truth of the wrong shape",
       [](HitFixture& f) {
         io::write_npy(f.dir / "gt_T.npy", {6, 3, 4}, std::vector<double>(72, 0.0));
       },
       {"gt_T.npy: shape (6, 3, 4); expected (F, 4, 4)"}},
      {"a side that is not left or right",
       [](HitFixture& f) { f.doc["hands"]["middle"] = f.doc["hands"]["left"]; },
       {"hands.middle: expected the side \"left\" or \"right\""}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string message = problems_after(c.breakage);
    CHECK_THAT(message, Contains("invalid HIT bundle") || Contains("format version"));
    for (const std::string& needle : c.needles) CHECK_THAT(message, Contains(needle));
  }
}

TEST_CASE("HIT bundle: every problem is listed, not just the first", "[hit][errors]") {
  const std::string message = problems_after([](HitFixture& f) {
    f.doc["camera"]["fy"] = -1;
    f.doc["frames"][2]["frame"] = 1;
    f.doc["segments"][1]["type"] = 3;
  });
  CHECK_THAT(message, Contains("3 problems") && Contains("camera.fy") &&
                          Contains("frames[2].frame") && Contains("segments[1].type"));
}

TEST_CASE("HIT bundle: files that are not bundles", "[hit][errors]") {
  TempDir dir;
  CHECK_THAT(error_message([&] { hit::load_bundle(dir / "nowhere"); }), Contains("nowhere"));
  CHECK_THAT(error_message([&] { hit::load_bundle(dir.path()); }), Contains("hit.json"));
  dir.write("hit.json", "{\"copvk_hit\": 1,");
  CHECK_THAT(error_message([&] { hit::load_bundle(dir.path()); }),
             Contains("hit.json: not valid JSON"));
  dir.write("hit.json", "[1, 2]");
  CHECK_THAT(error_message([&] { hit::load_bundle(dir.path()); }),
             Contains("expected a JSON object, got an array of 2"));
}

TEST_CASE("hit bundle: a hostile hit.json fails cleanly, naming the file", "[hit][hostile]") {
  TempDir dir;
  const auto file = dir / "hit.json";
  const auto refuses = [&](const std::string& expected) {
    const std::string message = error_message([&] { hit::load_bundle(dir.path()); });
    CHECK_THAT(message, Contains(file.string()) && Contains(expected));
    CHECK(message.size() < 400);  // no file contents quoted
  };
  SECTION("a FIFO, which would block a read forever") {
    REQUIRE(mkfifo(file.c_str(), 0600) == 0);
    refuses("is a FIFO");
  }
  SECTION("a directory") {
    std::filesystem::create_directory(file);
    refuses("is a directory");
  }
  SECTION("a number beyond a double, beside a long string") {
    write_text(file, "{\"copvk_hit\": 1e400, \"name\": \"" + std::string(200000, 'x') + "\"}");
    refuses("a number beyond the range of a double");
  }
  SECTION("a long invalid literal") {
    write_text(file, "{\"copvk_hit\": tru" + std::string(200000, 'e') + "}");
    refuses("invalid literal");
  }
  SECTION("arrays nested 100,000 deep") {
    write_text(file, "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
    refuses("deeper than 128 levels");
  }
}

TEST_CASE("hit bundle: paths that lead outside the bundle are refused unless allowed",
          "[hit][hostile]") {
  TempDir root;
  const std::filesystem::path bundle = root.path() / "bundle", elsewhere = root.path() / "other";
  std::filesystem::create_directories(bundle);
  std::filesystem::create_directories(elsewhere);
  HitFixture fixture(bundle);
  std::filesystem::copy_file(bundle / "object.obj", elsewhere / "object.obj");
  // A file elsewhere whose first line a careless error message would show.
  write_text(elsewhere / "secret.json", "SECRET-LINE-1234\n");
  const auto refused = [&](const std::string& member) {
    fixture.write_json();
    const std::string message = error_message([&] { hit::load_bundle(bundle); });
    CHECK_THAT(message, Contains(member) && Contains("resolves outside the bundle") &&
                            Contains("--allow-outside-paths"));
    CHECK_THAT(message, !Contains("SECRET"));
    return message;
  };
  SECTION("an absolute path") {
    fixture.doc["object"]["mesh"] = (elsewhere / "object.obj").string();
    refused("object.mesh");
    hit::LoadOptions allow;
    allow.allow_outside_paths = true;
    CHECK(hit::load_bundle(bundle, allow).object.mesh == elsewhere / "object.obj");
  }
  SECTION("a path through '..'") {
    fixture.doc["object"]["mesh"] = "../other/object.obj";
    refused("object.mesh");
  }
  SECTION("'..' that comes back inside is fine") {
    fixture.doc["object"]["mesh"] = "../bundle/object.obj";
    fixture.write_json();
    CHECK_NOTHROW(hit::load_bundle(bundle));
  }
  SECTION("a symlink inside the bundle to a file outside") {
    std::filesystem::create_symlink(elsewhere / "object.obj", bundle / "linked.obj");
    fixture.doc["object"]["mesh"] = "linked.obj";
    refused("object.mesh");
  }
  SECTION("a topology outside, whose contents are never quoted") {
    fixture.doc["hands"]["left"]["topology"] = (elsewhere / "secret.json").string();
    refused("hands.left.topology");
  }
  SECTION("a mask outside, and a missing file outside: both only refused") {
    fixture.doc["frames"][1]["object_mask"] = "/etc/passwd";
    fixture.doc["frames"][2]["object_mask"] = "/no/such/file.png";
    const std::string message = refused("frames[1].object_mask");
    CHECK_THAT(message, Contains("frames[2].object_mask") && !Contains("does not exist"));
  }
}
