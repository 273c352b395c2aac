#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "copvk/engine/error.h"
#include "hit/bundle.h"
#include "hit/fingertip_gaps.h"
#include "hit/grasp_timeline.h"
#include "hit/json_fields.h"
#include "io/atomic_file.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

std::string describe(const hit::Segment& s) {
  std::string out = hit::segment_type_name(s.type);
  if (s.hand) out += "(" + *s.hand + ")";
  out += " " + std::to_string(s.first) + "-" + std::to_string(s.last);
  return out;
}

// E_pull's premise on the bundle's own hand segments: how near the exact fingertips come.
void print_fingertip_gaps(const hit::Bundle& b) {
  constexpr double kTouching = 0.005;
  const auto gaps = hit::fingertip_gaps(b);
  bool header = false;
  for (const hit::Segment& s : b.segments) {
    if (!s.hand || !gaps.contains(*s.hand)) continue;
    const hit::GapSummary g =
        hit::summarise_gaps(gaps.at(*s.hand), s.first_index, s.last_index, kTouching);
    if (g.frames == 0) continue;
    if (!header)
      std::cout << "fingertips at the truth (each fingertip region's vertex nearest the object's "
                   "surface; 0 inside):\n";
    header = true;
    std::printf("  %-22s %.2f cm off on average, %.1f of the regions within %.1f cm\n",
                describe(s).c_str(), 100 * g.mean_m, g.mean_touching, 100 * kTouching);
  }
}

// Rewrites the bundle's hit.json with `segments`, after the bundle with them has validated;
// on any problem hit.json stays as it was.
void replace_segments(const fs::path& bundle, const std::vector<hit::Segment>& segments) {
  const fs::path file = fs::is_directory(bundle) ? bundle / "hit.json" : bundle;
  nlohmann::json doc = hit::read_json_file(file, "HIT bundle");
  doc["segments"] = hit::segments_json(segments);
  // Beside hit.json, so that the paths it names resolve the same.
  const fs::path staged =
      file.parent_path() / ("." + file.filename().string() + ".grasps-" + std::to_string(getpid()));
  io::write_text_file_atomic(staged, doc.dump(1) + "\n");
  try {
    hit::load_bundle(staged);
  } catch (...) {
    fs::remove(staged);
    throw;
  }
  fs::rename(staged, file);
  std::cout << "wrote " << segments.size() << " segments into " << file.string() << "\n";
}

}  // namespace

void add_grasps_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "grasps",
      "Find stable grasps in a bundle's 3D ground truth (paper eq. 1) and the timeline they give");
  auto dir = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  auto tau = std::make_shared<double>(0.5);
  auto write_bundle = std::make_shared<bool>(false);
  cmd->add_option("HIT_DIR", *dir, "Bundle with ground-truth hands and object poses")->required();
  cmd->add_option("--tau", *tau, "Contact-set IoU every pair of a stable grasp's frames exceeds")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--json", *json_out, "Write {\"segments\": [...]} in the bundle's format");
  cmd->add_flag("--write-bundle", *write_bundle,
                "Replace the bundle's segments with the timeline found (checked first)");
  cmd->callback([dir, json_out, tau, write_bundle] {
    const hit::Bundle b = hit::load_bundle(*dir);
    const auto contacts = hit::ground_truth_contacts(b);
    for (const auto& [side, sets] : contacts) {
      std::size_t touching = 0;
      for (const auto& s : sets) touching += !s.empty();
      std::cout << side << " hand: in contact in " << touching << " of " << sets.size()
                << " frames\n";
    }
    const auto segments = hit::grasp_timeline(b, contacts, *tau);
    std::cout << "found (tau " << *tau << "):";
    for (const auto& s : segments) std::cout << " " << describe(s);
    std::cout << "\nbundle's:  ";
    for (const auto& s : b.segments) std::cout << " " << describe(s);
    std::cout << "\n";
    if (!b.ground_truth->T_world_from_object.empty()) print_fingertip_gaps(b);
    if (*write_bundle) replace_segments(*dir, segments);
    if (json_out->empty()) return;
    io::write_text_file_atomic(
        *json_out, nlohmann::json{{"segments", hit::segments_json(segments)}}.dump(1) + "\n");
  });
}

}  // namespace copvk::cli
