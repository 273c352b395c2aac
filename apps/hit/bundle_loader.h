#pragma once
// Reading a HIT bundle, for load_bundle (hit/bundle.h): the loader that checks every member of
// hit.json and every file it names, gathering every problem before it throws. Its parts:
// load_bundle.cpp (the document, object, camera, world), load_bundle_frames.cpp (frames, masks,
// hands) and load_bundle_timeline.cpp (segments, ground truth).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hit/bundle.h"
#include "hit/json_fields.h"
#include "hit/problems.h"
#include "io/npy.h"

namespace copvk::hit {

class BundleLoader {
 public:
  using json = nlohmann::json;
  static constexpr int kFormatVersion = 1;

  BundleLoader(const std::filesystem::path& directory, const std::filesystem::path& json_file,
               const LoadOptions& options)
      : f(problems, json_file), json_file_(json_file), options_(options) {
    bundle.directory = directory;
    bundle.json_file = json_file;
  }

  Bundle load();

 private:
  Problems problems;
  JsonFields f;
  std::filesystem::path json_file_;
  LoadOptions options_;
  Bundle bundle;
  std::vector<bool> mask_known;  // per frame: whether its object mask was read

  std::size_t frame_count() const { return bundle.frames.size(); }

  // The file a string member names, relative to the bundle; a problem when it does not exist.
  std::optional<std::filesystem::path> named_file(const json& object, const std::string& key,
                                                  const std::string& path, bool required);

  std::optional<std::filesystem::path> existing(const std::string& name, const std::string& at);

  void read_version(const json& doc);

  void read_object(const json& doc);

  // A non-zero 3-vector, normalised.
  std::optional<std::array<double, 3>> direction(const json& value, const std::string& at);

  void read_world(const json& doc);

  void read_symmetry(const json& s);

  std::optional<Camera> read_camera(const json& c, const std::string& path);

  void read_frames(const json& doc, bool camera_ok);

  // Mask sizes against the frame's camera; whether the object is visible. True when the
  // object mask could be read and has the right size.
  bool check_masks(Frame& fr, const std::string& at);

  // An (F, ...) array of the bundle's frames; nullopt and a problem when its shape differs.
  std::optional<io::NpyArray> frame_array(const std::filesystem::path& file, const std::string& at,
                                          std::vector<std::size_t> trailing,
                                          const std::string& expected);

  // Per frame: nullopt for an all-NaN matrix (no detection / unknown), else a rigid transform.
  std::optional<std::vector<std::optional<Matrix4>>> transforms(const io::NpyArray& a,
                                                                const std::filesystem::path& file);

  void read_hands(const json& doc);

  std::optional<std::size_t> frame_index(std::int64_t number) const;

  void read_segments(const json& doc);

  // Hands that failed to load were reported already; do not report them again as missing.
  static bool hands_named_but_broken(const json& doc, const std::string& side);

  // A segment needs something to fit: a frame with the object visible (and, for hand
  // segments, the hand detected).
  void check_segment_frames(const Segment& s, const std::string& at);

  void read_ground_truth(const json& doc);

  void read_ground_truth_hands(const json& hands, GroundTruth& g);

  // {"threshold_m": 0.01, "frames": [[vertex indices], ...]}, one list per frame.
  std::optional<std::vector<std::vector<std::uint32_t>>> read_contacts(
      const std::filesystem::path& file, std::size_t vertex_count);
};

}  // namespace copvk::hit
