#include "support/hit_fixture.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "io/image_io.h"
#include "io/npy.h"

namespace copvk::test {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<double> translation(double x, double y, double z) {
  return {1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1};
}

}  // namespace

HitFixture::HitFixture(const fs::path& d) : dir(d) {
  fs::create_directories(dir / "masks");
  std::ofstream(dir / "object.obj") << "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\n"
                                       "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  json hand = {
      {"faces", json::array()}, {"contact_regions", json::array()}, {"fingertip_regions", 5}};
  for (int i = 0; i + 2 < kHandVertices; ++i) hand["faces"].push_back({i, i + 1, i + 2});
  for (int r = 0; r < 8; ++r) hand["contact_regions"].push_back({r, (r + 1) % kHandVertices});
  std::ofstream(dir / "hand_topology.json") << hand.dump();

  std::vector<double> vertices, hand_T, gt;
  doc = {{"copvk_hit", 1.1},
         {"name", "fixture"},
         {"world", {{"up", {0, 0, 1}}}},
         {"object", {{"mesh", "object.obj"}, {"category", "mug"}, {"mesh_units", "m"}}},
         {"camera",
          {{"width", kWidth}, {"height", kHeight}, {"fx", 60}, {"fy", 60}, {"cx", 32}, {"cy", 24}}},
         {"hands",
          {{"left",
            {{"topology", "hand_topology.json"},
             {"vertices", "left_vertices.npy"},
             {"T_camera_from_hand", "left_T.npy"}}}}},
         {"frames", json::array()},
         {"segments",
          {{{"type", "static"}, {"first", 100}, {"last", 101}, {"hand", nullptr}},
           {{"type", "stable"}, {"first", 101}, {"last", 104}, {"hand", "left"}},
           {{"type", "unstable"}, {"first", 104}, {"last", 105}, {"hand", "left"}}}},
         {"ground_truth", {{"T_world_from_object", "gt_T.npy"}}}};
  for (int t = 0; t < kFrames; ++t) {
    const std::string mask = "masks/" + std::to_string(100 + t) + ".png";
    std::vector<float> pixels(kWidth * kHeight, 0.0f);
    for (int y = 18; y < 30; ++y)
      for (int x = 20 + t; x < 36 + t; ++x) pixels[y * kWidth + x] = 1.0f;
    io::write_gray_image(dir / mask, kWidth, kHeight, pixels);
    json frame = {{"frame", 100 + t},
                  {"object_mask", mask},
                  {"T_world_from_camera", translation(0.01 * t, 0, 0)}};
    if (t == 3) {
      std::vector<float> hand_mask(kWidth * kHeight, 0.0f);
      for (int x = 0; x < 10; ++x) hand_mask[x] = 1.0f;
      io::write_gray_image(dir / "masks/hand_103.png", kWidth, kHeight, hand_mask);
      frame["occluder_masks"] = {"masks/hand_103.png"};
    }
    doc["frames"].push_back(frame);
    for (int v = 0; v < kHandVertices; ++v)
      for (double c : {0.01 * v, 0.02, 0.4}) vertices.push_back(t == 2 ? std::nan("") : c);
    const auto T = t == 2 ? std::vector<double>(16, std::nan("")) : translation(0, 0, 0.4);
    hand_T.insert(hand_T.end(), T.begin(), T.end());
    const auto G = translation(0.02, 0, 0.45);
    gt.insert(gt.end(), G.begin(), G.end());
  }
  io::write_npy(dir / "left_vertices.npy", {kFrames, kHandVertices, 3}, vertices);
  io::write_npy(dir / "left_T.npy", {kFrames, 4, 4}, hand_T, io::NpyType::Float64);
  io::write_npy(dir / "gt_T.npy", {kFrames, 4, 4}, gt, io::NpyType::Float64);
  write_json();
}

void HitFixture::write_json() const { std::ofstream(dir / "hit.json") << doc.dump(2); }

}  // namespace copvk::test
