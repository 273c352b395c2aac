// The files a run writes (docs/format.md, "Outputs"), on the fixture bundle.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cop/rigid.h"
#include "hit/bundle.h"
#include "hit/timeline.h"
#include "io/image_io.h"
#include "io/triangle_mesh.h"
#include "results/overlay.h"
#include "results/poses_file.h"
#include "results/progress.h"
#include "results/run_files.h"
#include "results/scene_glb.h"
#include "support/files.h"
#include "support/hit_fixture.h"

using namespace copvk;
using Catch::Matchers::Contains;
using hit::Matrix4;

namespace {

Matrix4 pose(double degrees_about_z, double x, double y, double z) {
  const Eigen::Matrix3d r(
      Eigen::AngleAxisd(degrees_about_z * M_PI / 180, Eigen::Vector3d::UnitZ()));
  Matrix4 m = cop::identity4();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r(i, j);
  m[3] = x, m[7] = y, m[11] = z;
  return m;
}

double z_angle(const Matrix4& m) { return std::atan2(m[4], m[0]) * 180 / M_PI; }

}  // namespace

TEST_CASE("poses: every frame once, optimised frames kept, the rest interpolated", "[results]") {
  test::TempDir dir;
  test::HitFixture fixture(dir.path());
  hit::Bundle b = hit::load_bundle(dir.path());
  // Fixture: frames 100-105, camera poses x = 0.01 t, left hand at z = 0.4 except frame 102;
  // segments static [100, 101], stable [101, 104] left, unstable [104, 105] left. The hand moves
  // by 2 cm in frame 103, so interpolating in the hand frame and in the world frame differ there.
  (*b.hands.at("left").T_camera_from_hand[3])[3] = 0.02;
  const std::vector<cop::PoseSample> samples = {{0, 0, pose(0, 0, 0, 0.5), 1.0},
                                                {1, 1, pose(0, 0, 0, 0.5), 1.0},
                                                {4, 1, pose(90, 0.06, 0, 0.5), 1.3},
                                                {5, 2, pose(90, 0.06, 0, 0.5), 1.3}};
  const auto poses = cop::complete_poses(hit::timeline(b), samples);
  REQUIRE(poses.size() == 6);
  for (int t = 0; t < 6; ++t) CHECK(poses[t].frame == 100 + t);
  CHECK(poses[0].segment == 0);
  CHECK(poses[1].segment == 1);  // shared with the static segment; optimised in the stable one
  CHECK(poses[4].segment == 1);
  CHECK(poses[5].segment == 2);
  for (int t : {0, 1, 4, 5}) CHECK(poses[t].optimised);
  for (int t : {2, 3}) CHECK_FALSE(poses[t].optimised);
  // Frame 103, w = 2/3: in the hand frame (the hand is seen at 101, 103 and 104).
  CHECK(z_angle(poses[3].T_camera_from_object) == Approx(60));
  CHECK(poses[3].T_camera_from_object[3] == Approx(0.02 + 0.04));  // carried by the hand
  REQUIRE(poses[3].T_hand_from_object);
  CHECK((*poses[3].T_hand_from_object)[11] == Approx(0.1));  // 0.5 - the hand's 0.4
  CHECK(poses[3].scale == Approx(1.2));
  // Frame 102, w = 1/3: no hand there, so in the world frame; the camera has moved by 0.02.
  CHECK_FALSE(poses[2].T_hand_from_object);
  CHECK(z_angle(poses[2].T_camera_from_object) == Approx(30));
  const double world_x = (2.0 / 3) * (0.01 + 0) + (1.0 / 3) * (0.04 + 0.06);
  CHECK(poses[2].T_world_from_object[3] == Approx(world_x));
  CHECK(poses[2].T_camera_from_object[3] == Approx(world_x - 0.02));
  // World poses compose the camera's.
  CHECK(poses[5].T_world_from_object[3] == Approx(0.05 + 0.06));
  // The rigid helpers: a transform times its inverse is the identity.
  for (const auto& p : poses) {
    const Matrix4 id =
        cop::multiply(cop::inverse_rigid(p.T_camera_from_object), p.T_camera_from_object);
    for (int k = 0; k < 16; ++k) CHECK(id[k] == Approx(cop::identity4()[k]).margin(1e-12));
  }

  results::write_poses_json(dir / "poses.json", poses, {"mug_1", std::string(64, 'a')});
  const auto doc = nlohmann::json::parse(test::read_file(dir / "poses.json"));
  CHECK(doc["copvk_poses"] == 1.1);
  CHECK(doc["bundle"]["name"] == "mug_1");
  CHECK(doc["bundle"]["sha256"] == std::string(64, 'a'));
  REQUIRE(doc["frames"].size() == 6);
  CHECK(doc["frames"][2]["T_hand_from_object"].is_null());
  CHECK(doc["frames"][3]["T_hand_from_object"].size() == 16);
  CHECK(doc["frames"][4]["optimised"] == true);
  CHECK(doc["frames"][5]["scale"].get<double>() == Approx(1.3));

  CHECK_THAT(test::error_message([&] {
               cop::complete_poses(hit::timeline(b), {samples[0], samples[1]});
             }),
             Contains("segment 2 (unstable 104-105) has no optimised frame"));
  CHECK_THAT(test::error_message([&] {
               cop::complete_poses(hit::timeline(b), {{5, 0, pose(0, 0, 0, 1), 1}});
             }),
             Contains("outside its segment"));
}

TEST_CASE("overlays: the object in yellow and the hand in blue over the image or the mask",
          "[results]") {
  const int W = 4, H = 2;
  io::Image image{W, H, 3, std::vector<float>(W * H * 3, 0.2f)};
  std::vector<float> object(W * H, 0.0f), hand(W * H, 0.0f);
  object[1] = 0.9f;  // pixel (1, 0)
  hand[2] = 0.7f;    // pixel (2, 0)
  object[3] = hand[3] = 1.0f;
  const auto rgb = results::overlay_rgb(image, {}, W, H, object, hand);
  const auto px = [&](int p) {
    return std::array<float, 3>{rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2]};
  };
  CHECK(px(0) == std::array<float, 3>{0.2f, 0.2f, 0.2f});
  CHECK(px(1)[0] > 0.6f);  // yellow: red and green up, blue down
  CHECK(px(1)[1] > 0.5f);
  CHECK(px(1)[2] < 0.2f);
  CHECK(px(2)[2] > 0.6f);  // blue
  CHECK(px(2)[0] < 0.2f);
  CHECK(px(3)[0] > px(3)[2]);  // the object is drawn over the hand
  // Without an image, the mask in grey.
  const std::vector<std::uint8_t> mask = {1, 0, 0, 0, 0, 0, 0, 0};
  const auto grey = results::overlay_rgb(std::nullopt, mask, W, H, {}, {});
  CHECK(grey[0] > grey[3]);
  test::TempDir dir;
  results::write_overlay(dir / "100.png", W, H, rgb);
  const io::Image back = io::read_image(dir / "100.png");
  CHECK(back.channels == 3);
  CHECK(back.pixels[3 * 2 + 2] == Approx(px(2)[2]).margin(1.0 / 255));
  CHECK_THROWS(results::overlay_rgb(image, {}, 5, 2, {}, {}));
}

namespace {

// The parts of a .glb the glTF 2.0 specification requires, checked independently of the writer.
void check_glb(const std::string& bytes) {
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  REQUIRE(bytes.size() >= 28);
  CHECK(u32(0) == 0x46546C67);
  CHECK(u32(4) == 2);
  CHECK(u32(8) == bytes.size());
  const std::uint32_t json_size = u32(12);
  CHECK(u32(16) == 0x4E4F534A);
  CHECK(json_size % 4 == 0);
  const auto doc = nlohmann::json::parse(bytes.substr(20, json_size));
  const std::size_t bin_at = 20 + json_size;
  const std::uint32_t bin_size = u32(bin_at);
  CHECK(u32(bin_at + 4) == 0x004E4942);
  CHECK(bin_at + 8 + bin_size == bytes.size());
  const std::size_t buffer_size = doc["buffers"][0]["byteLength"];
  CHECK(buffer_size <= bin_size);
  CHECK(bin_size - buffer_size < 4);
  const char* bin = bytes.data() + bin_at + 8;
  for (const auto& v : doc["bufferViews"]) {
    CHECK(v["byteOffset"].get<std::size_t>() % 4 == 0);
    CHECK(v["byteOffset"].get<std::size_t>() + v["byteLength"].get<std::size_t>() <= buffer_size);
  }
  const auto floats = [&](int accessor) {
    const auto& a = doc["accessors"][accessor];
    const auto& v = doc["bufferViews"][a["bufferView"].get<int>()];
    const std::size_t width = a["type"] == "SCALAR" ? 1 : a["type"] == "VEC3" ? 3 : 4;
    REQUIRE(a["componentType"] == 5126);
    REQUIRE(a["count"].get<std::size_t>() * width * 4 <= v["byteLength"].get<std::size_t>());
    std::vector<float> out(a["count"].get<std::size_t>() * width);
    std::memcpy(out.data(), bin + v["byteOffset"].get<std::size_t>(), out.size() * 4);
    return std::pair{out, width};
  };
  for (const auto& mesh : doc["meshes"])
    for (const auto& p : mesh["primitives"]) {
      const int position = p["attributes"]["POSITION"];
      const auto& a = doc["accessors"][position];
      REQUIRE(a.contains("min"));  // required for POSITION
      const auto [values, width] = floats(position);
      for (std::size_t c = 0; c < width; ++c) {
        float lo = 3e38f, hi = -3e38f;
        for (std::size_t i = c; i < values.size(); i += width)
          lo = std::min(lo, values[i]), hi = std::max(hi, values[i]);
        CHECK(a["min"][c].get<float>() == lo);
        CHECK(a["max"][c].get<float>() == hi);
      }
      const auto& ia = doc["accessors"][p["indices"].get<int>()];
      CHECK(ia["componentType"] == 5125);
      const auto& iv = doc["bufferViews"][ia["bufferView"].get<int>()];
      std::vector<std::uint32_t> idx(ia["count"].get<std::size_t>());
      std::memcpy(idx.data(), bin + iv["byteOffset"].get<std::size_t>(), idx.size() * 4);
      for (std::uint32_t i : idx) CHECK(i < a["count"].get<std::uint32_t>());
      CHECK(p["material"].get<std::size_t>() < doc["materials"].size());
    }
  for (const auto& s : doc["animations"][0]["samplers"]) {
    const auto& input = doc["accessors"][s["input"].get<int>()];
    REQUIRE(input.contains("min"));  // required for animation inputs
    const auto [times, w1] = floats(s["input"]);
    for (std::size_t i = 1; i < times.size(); ++i) CHECK(times[i] > times[i - 1]);
    CHECK(doc["accessors"][s["output"].get<int>()]["count"] == input["count"]);
  }
  for (const auto& c : doc["animations"][0]["channels"]) {
    CHECK(c["target"]["node"].get<std::size_t>() < doc["nodes"].size());
    if (c["target"]["path"] == "rotation") {
      const auto [q, w] =
          floats(doc["animations"][0]["samplers"][c["sampler"].get<int>()]["output"]);
      for (std::size_t i = 0; i < q.size(); i += 4)
        CHECK(std::sqrt(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] +
                        q[i + 3] * q[i + 3]) == Approx(1).epsilon(1e-5));
    }
  }
}

}  // namespace

TEST_CASE("scene.glb: an animated glTF binary the specification accepts", "[results]") {
  const results::SceneMesh object{{0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f},
                                  {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}};
  const std::vector<std::uint32_t> hand_faces = {0, 1, 2};
  std::vector<results::SceneFrame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[i].time_s = i / 30.0;
    frames[i].T_world_from_object = pose(40.0 * i, 0.1 * i, 0, 0.5);
    frames[i].scale = 1.0 + 0.1 * i;
    if (i != 1) frames[i].hand_vertices = {0, 0, 0.5f, 0.05f, 0, 0.5f, 0, 0.05f, 0.5f + 0.01f * i};
  }
  test::TempDir dir;
  results::write_scene_glb(dir / "scene.glb", object, hand_faces, frames);
  const std::string bytes = test::read_file(dir / "scene.glb");
  check_glb(bytes);
  const auto doc = nlohmann::json::parse(bytes.substr(20, [&] {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 12, 4);
    return n;
  }()));
  CHECK(doc["nodes"].size() == 3);  // the object and two hands
  CHECK(doc["animations"][0]["channels"].size() == 5);
  // copvk's own glTF reader loads it: the object, and the hands at their rest scale 0.
  const auto mesh = io::load_mesh(dir / "scene.glb");
  CHECK(mesh.vertex_count() == 4 + 3 + 3);
  CHECK(mesh.face_count() == 4 + 1 + 1);
  CHECK(dir.entries().size() == 1);
  frames[2].time_s = frames[1].time_s;
  CHECK_THROWS_WITH(results::write_scene_glb(dir / "bad.glb", object, hand_faces, frames),
                    Contains("increase strictly"));
}

TEST_CASE("run files: an output is replaced whole, only when a run finishes", "[results]") {
  const auto put = [](const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file) << text;
  };
  test::TempDir dir;
  const auto out = dir / "out";
  namespace fs = std::filesystem;
  {
    results::RunOutput first(out);
    CHECK(fs::is_directory(first.dir() / "overlays"));
    CHECK(fs::exists(first.dir() / ".copvk-output"));
    CHECK_FALSE(fs::exists(out));  // nothing at OUT until the run finishes
    put(first.dir() / "overlays" / "105.png", "first run's frame 105");
    put(first.dir() / "poses.json", "first");
    first.finish();
  }
  CHECK(fs::exists(out / "DONE"));
  {
    results::RunOutput failing(out);
    put(failing.dir() / "poses.json", "second, never finished");
    // While it runs, the earlier output is complete and untouched, and nobody else may write.
    CHECK(test::read_file(out / "poses.json") == "first");
    CHECK(fs::exists(out / "DONE"));
    CHECK_THAT(test::error_message([&] { results::RunOutput{out}; }),
               Contains(out.string() + ": copvk (pid ") && Contains("is writing this output"));
  }  // fails: destroyed without finish()
  CHECK(test::read_file(out / "poses.json") == "first");
  CHECK(fs::exists(out / "DONE"));
  {
    results::RunOutput second(out);
    put(second.dir() / "poses.json", "second");
    second.finish();
  }
  CHECK(test::read_file(out / "poses.json") == "second");
  CHECK_FALSE(fs::exists(out / "overlays" / "105.png"));  // no file of the earlier run
  CHECK(fs::exists(out / "DONE"));
  // Nothing is left beside OUT but the user's own files.
  std::vector<std::string> beside;
  for (const auto& e : fs::directory_iterator(dir.path())) beside.push_back(e.path().filename());
  std::sort(beside.begin(), beside.end());
  CHECK(beside == std::vector<std::string>{"out"});
  // A trailing separator names the same folder, not something inside it.
  {
    results::RunOutput slash(dir.path().string() + "/out/");
    put(slash.dir() / "poses.json", "third");
    CHECK(slash.dir().parent_path() == dir.path());
    slash.finish();
  }
  CHECK(test::read_file(out / "poses.json") == "third");
  for (const char* name : {".", "..", "./"})
    CHECK_THAT(test::error_message([&] { results::RunOutput{name}; }),
               Contains("expected an output folder's name"));
  // Missing parents are made, as before staging.
  results::RunOutput(dir / "new" / "nested" / "out").finish();
  CHECK(fs::exists(dir / "new" / "nested" / "out" / "DONE"));
  // Never into someone's own files, nor into the current directory by an empty -o.
  const auto own = dir / "own";
  fs::create_directories(own);
  dir.write("own/poses.json", "my own poses");
  CHECK_THAT(test::error_message([&] { results::RunOutput{own}; }),
             Contains(own.string() + ": a folder that is not a copvk output"));
  CHECK(test::read_file(own / "poses.json") == "my own poses");
  CHECK_THAT(test::error_message([&] { results::RunOutput{""}; }),
             Contains("-o: expected an output directory, got an empty path"));
  dir.write("own/run.json", "{}");  // an output of a copvk from before the marker
  results::RunOutput(own).finish();
  CHECK(fs::exists(own / ".copvk-output"));
  CHECK_FALSE(fs::exists(own / "poses.json"));
}

TEST_CASE("run files: a writer that died leaves no lock and no staging behind", "[results]") {
  test::TempDir dir;
  const auto out = dir / "out";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    results::RunOutput dying(out);
    _exit(0);  // as if killed: no destructor, no finish
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  namespace fs = std::filesystem;
  CHECK(fs::exists(dir / ".out.lock"));  // the file stays; the kernel dropped its lock
  CHECK(fs::exists(dir / (".out.partial-" + std::to_string(child))));
  {
    results::RunOutput next(out);
    CHECK_FALSE(fs::exists(dir / (".out.partial-" + std::to_string(child))));
    next.finish();
  }
  CHECK(fs::exists(out / "DONE"));
}

TEST_CASE("run files: segments.json, run.json and DONE", "[results]") {
  test::TempDir dir;
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  results::SegmentReport s;
  s.type = "stable";
  s.first = 101;
  s.last = 104;
  s.hand = "left";
  s.frames_used = {101, 103, 104};
  s.initialisations = {{"prior 0", 1.5, 0.2, 0.01, 0.02, 0, 0, 1.73, 0.61},
                       {"prior 1", 0.9, 0.1, 0, 0.01, 0.003, 0.004, 1.017, 0.78}};
  s.chosen = 1;
  s.reason = "highest mean IoU (0.78)";
  std::array<double, 16> shifted{1, 0, 0, 0.004, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  s.hand_corrections.assign(3, shifted);
  results::write_segments_json(out / "segments.json", {s});
  const auto seg = nlohmann::json::parse(test::read_file(out / "segments.json"));
  CHECK(seg["segments"][0]["initialisations"][1]["energies"]["total"].get<double>() ==
        Approx(1.017));
  CHECK(seg["segments"][0]["initialisations"][1]["energies"]["smoothness"].get<double>() ==
        Approx(0.003));
  CHECK(seg["segments"][0]["initialisations"][1]["energies"]["hand_prior"].get<double>() ==
        Approx(0.004));
  REQUIRE(seg["segments"][0]["hand_corrections"].size() == 3);
  CHECK(seg["segments"][0]["hand_corrections"][2][3].get<double>() == 0.004);
  CHECK(seg["segments"][0]["chosen"] == 1);
  CHECK(seg["segments"][0]["hand"] == "left");
  results::RunInfo run{"0.1.0", "llvmpipe", "Mesa 22.3.6", {{"iters", 200}}, 7, {{"total", 12.5}}};
  results::write_run_json(out / "run.json", run);
  const auto r = nlohmann::json::parse(test::read_file(out / "run.json"));
  CHECK(r["settings"]["iters"] == 200);
  CHECK(r["timings_s"]["total"].get<double>() == 12.5);
  results::write_done(out);
  CHECK(std::filesystem::exists(out / "DONE"));
  s.chosen = 2;
  CHECK_THROWS_WITH(results::write_segments_json(out / "x.json", {s}),
                    Contains("no chosen initialisation"));
}

TEST_CASE("progress: a line per visit off a terminal, a bar on one, JSON lines on request",
          "[results]") {
  CHECK(results::parse_progress_mode("jsonl") == results::ProgressMode::Jsonl);
  CHECK(results::parse_progress_mode("lines") == results::ProgressMode::Lines);
  CHECK_THAT(test::error_message([] { results::parse_progress_mode("loud"); }),
             Contains("--progress: expected auto, bar, lines, jsonl or none, got 'loud'"));
  // Visits 1 and 2 of 5 (segment 3, stable), `steps` steps each.
  const auto capture = [](results::ProgressMode mode, int steps) {
    std::FILE* f = std::tmpfile();
    {
      results::Progress p(mode, f);
      for (std::size_t visit = 1; visit <= 2; ++visit)
        for (int s = 1; s <= steps; ++s)
          p.update({visit, 5, 3, "stable", std::size_t(s), std::size_t(steps), 11, 1.5});
      p.finish("5 segments done");
    }
    std::rewind(f);
    std::string text;
    for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
    std::fclose(f);
    return text;
  };
  const auto count = [](const std::string& text, char c) {
    return std::count(text.begin(), text.end(), c);
  };
  // A temporary file is not a terminal: auto means one plain line per visit.
  const std::string lines = capture(results::ProgressMode::Auto, 3);
  CHECK(count(lines, '\n') == 3);
  CHECK(count(lines, '\r') == 0);
  CHECK_THAT(lines, Contains("visit 1/5: segment 3 (stable), 3 steps, 11 starts, E 1.5") &&
                        Contains("left\nvisit 2/5") && Contains("5 segments done\n"));
  const std::string json = capture(results::ProgressMode::Jsonl, 3);
  CHECK(count(json, '\n') == 7);
  const auto first = nlohmann::json::parse(json.substr(0, json.find('\n')));
  CHECK(first["event"] == "step");
  CHECK(first["visit"] == 1);
  CHECK(first["segment"] == 3);
  CHECK(first["steps"] == 3);
  CHECK_THAT(json, Contains("\"event\":\"done\""));
  const std::string bar = capture(results::ProgressMode::Bar, 200);
  CHECK_THAT(bar, Contains("\rvisit 2/5 segment 3 stable") && Contains("step 200/200") &&
                      Contains("[####################]") && Contains(" left") &&
                      Contains("5 segments done\n"));
  CHECK(count(bar, '\r') < 50);  // throttled, not 400 redraws
  // One bar per visit: each finished visit's bar ends its line.
  CHECK(count(bar, '\n') == 3);
  CHECK_THAT(bar, Contains("visit 1/5 segment 3 stable") && Contains("step 200/200, 11 starts"));
  CHECK(capture(results::ProgressMode::None, 3).empty());
}
