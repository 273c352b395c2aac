#include "results/read_poses.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "hit/json_fields.h"
#include "hit/problems.h"

namespace copvk::results {

using nlohmann::json;

namespace {

void check_made_from(const json& doc, const std::filesystem::path& file, const hit::Bundle& bundle,
                     const std::string& bundle_sha256, hit::JsonFields& f,
                     std::vector<std::string>& warnings) {
  const json* made_from = f.member(doc, "bundle", "", false);
  if (!made_from) {
    warnings.push_back(file.string() +
                       ": names no bundle (written by a copvk before 1.1); cannot check that it "
                       "was made from " +
                       bundle.directory.string());
    return;
  }
  if (!made_from->is_object()) {
    f.problem("bundle", "expected {\"name\", \"sha256\"}, got " + hit::describe(*made_from));
    return;
  }
  const auto name = f.string(*made_from, "name", "bundle"),
             sha256 = f.string(*made_from, "sha256", "bundle");
  if (!name || !sha256 || *sha256 == bundle_sha256) return;
  f.problem("bundle.sha256", "these poses were made from the bundle \"" + *name + "\" (sha256 " +
                                 sha256->substr(0, 12) + "...), not from " +
                                 bundle.directory.string() + " (\"" + bundle.name + "\", sha256 " +
                                 bundle_sha256.substr(0, 12) +
                                 "...); expected the bundle the run read");
}

}  // namespace

std::vector<cop::FramePose> read_poses_json(const std::filesystem::path& file,
                                            const hit::Bundle& bundle,
                                            const std::string& bundle_sha256,
                                            std::vector<std::string>& warnings) {
  const json doc = hit::read_json_file(file, "poses file");
  hit::Problems problems;
  hit::JsonFields f(problems, file);
  const std::string title = "invalid poses file " + file.string();
  if (!doc.is_object()) {
    f.problem("", "expected a JSON object, got " + hit::describe(doc));
    problems.throw_if_any(title);
  }
  if (const auto version = f.number(doc, "copvk_poses", ""); version && std::floor(*version) != 1)
    f.problem("copvk_poses", "format version " + std::to_string(*version) +
                                 " is not 1: this copvk reads version 1 only");
  const json* frames = f.member(doc, "frames", "", true);
  if (frames && !frames->is_array()) {
    f.problem("frames", "expected an array of frame records, got " + hit::describe(*frames));
    frames = nullptr;
  }
  problems.throw_if_any(title);
  check_made_from(doc, file, bundle, bundle_sha256, f, warnings);
  problems.throw_if_any(title);

  std::map<std::int64_t, std::size_t> index_of;  // source frame number -> bundle frame index
  for (std::size_t i = 0; i < bundle.frames.size(); ++i) index_of[bundle.frames[i].number] = i;
  std::vector<std::optional<cop::FramePose>> by_index(bundle.frames.size());
  for (std::size_t r = 0; r < frames->size(); ++r) {
    const std::string at = hit::index_path("frames", r);
    const json& rec = (*frames)[r];
    if (!rec.is_object()) {
      f.problem(at, "expected a frame record object, got " + hit::describe(rec));
      continue;
    }
    cop::FramePose p;
    const auto number = f.integer(rec, "frame", at);
    const auto segment = f.integer(rec, "segment", at);
    const auto scale = f.number(rec, "scale", at);
    std::optional<hit::Matrix4> camera, world;
    if (const json* m = f.member(rec, "T_camera_from_object", at, true))
      camera = f.rigid(*m, at + ".T_camera_from_object");
    if (const json* m = f.member(rec, "T_world_from_object", at, true))
      world = f.rigid(*m, at + ".T_world_from_object");
    if (const json* m = f.member(rec, "T_hand_from_object", at, false); m && !m->is_null())
      p.T_hand_from_object = f.rigid(*m, at + ".T_hand_from_object");
    if (const json* m = f.member(rec, "optimised", at, false)) {
      if (m->is_boolean())
        p.optimised = m->get<bool>();
      else
        f.problem(at + ".optimised", "expected true or false, got " + hit::describe(*m));
    }
    if (scale && !(*scale > 0))
      f.problem(at + ".scale", "expected a scale > 0, got " + std::to_string(*scale));
    if (!number || !segment || !scale || !camera || !world) continue;
    const auto it = index_of.find(*number);
    if (it == index_of.end()) {
      f.problem(at + ".frame", "frame " + std::to_string(*number) + " is not in the bundle " +
                                   bundle.directory.string());
      continue;
    }
    if (*segment < 0 || std::size_t(*segment) >= bundle.segments.size()) {
      f.problem(at + ".segment", "expected a segment index below " +
                                     std::to_string(bundle.segments.size()) + ", got " +
                                     std::to_string(*segment));
      continue;
    }
    const hit::Segment& s = bundle.segments[std::size_t(*segment)];
    if (it->second < s.first_index || it->second > s.last_index) {
      f.problem(at + ".frame", "frame " + std::to_string(*number) + " lies outside its segment " +
                                   std::to_string(*segment) + " (" + std::to_string(s.first) + "-" +
                                   std::to_string(s.last) + ")");
      continue;
    }
    if (by_index[it->second]) {
      f.problem(at + ".frame", "frame " + std::to_string(*number) + " has a second record");
      continue;
    }
    p.frame = *number;
    p.segment = std::size_t(*segment);
    p.scale = *scale;
    p.T_camera_from_object = *camera;
    p.T_world_from_object = *world;
    by_index[it->second] = p;
  }
  for (std::size_t si = 0; si < bundle.segments.size(); ++si) {
    const hit::Segment& s = bundle.segments[si];
    for (std::size_t i = s.first_index; i <= s.last_index; ++i)
      if (!by_index[i]) {
        f.problem("frames", "frame " + std::to_string(bundle.frames[i].number) + " of segment " +
                                std::to_string(si) + " has no record");
        break;
      }
  }
  problems.throw_if_any(title);
  std::vector<cop::FramePose> out;
  for (auto& p : by_index)
    if (p) out.push_back(*p);
  return out;
}

}  // namespace copvk::results
