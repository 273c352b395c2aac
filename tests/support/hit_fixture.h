#pragma once
// A small, valid HIT bundle written into a directory, as an independent tool would write it
// (plain files: OBJ, PNG masks, .npy arrays, JSON), for loader and validation tests to break.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace copvk::test {

struct HitFixture {
  static constexpr int kFrames = 6, kWidth = 64, kHeight = 48, kHandVertices = 10;
  // Frames 100..105; segments static [100, 101], stable [101, 104] left, unstable [104, 105]
  // left; the left hand is not detected in frame 102; ground truth for all frames.
  nlohmann::json doc;

  // Writes every file and hit.json into `dir`.
  explicit HitFixture(const std::filesystem::path& dir);
  // Rewrites hit.json from `doc`.
  void write_json() const;

  std::filesystem::path dir;
};

}  // namespace copvk::test
