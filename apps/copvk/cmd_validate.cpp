#include <iostream>
#include <map>

#include "bundle_options.h"
#include "commands.h"
#include "hit/bundle.h"

namespace copvk::cli {

void add_validate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "validate",
      "Check a HIT bundle (docs/format.md) and everything it names, listing every problem");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("HIT_DIR", *dir, "Bundle directory (or its hit.json)")->required();
  auto options = std::make_shared<hit::LoadOptions>();
  add_bundle_options(*cmd, *options);
  cmd->callback([dir, options] {
    const hit::Bundle b = hit::load_bundle(*dir, *options);
    for (const std::string& w : b.warnings) std::cerr << "copvk: warning: " << w << "\n";
    std::map<std::string, int> types;
    for (const auto& s : b.segments) ++types[hit::segment_type_name(s.type)];
    std::size_t visible = 0;
    for (const auto& f : b.frames) visible += f.object_visible;
    std::cout << "ok: " << b.name << ": " << b.frames.size() << " frames (" << visible
              << " with the object visible), " << b.segments.size() << " segments (";
    const char* sep = "";
    for (const auto& [type, n] : types) {
      std::cout << sep << n << " " << type;
      sep = ", ";
    }
    std::cout << "), hands:";
    if (b.hands.empty()) std::cout << " none";
    for (const auto& [side, h] : b.hands) {
      std::size_t detected = 0;
      for (const auto& T : h.T_camera_from_hand) detected += T.has_value();
      std::cout << " " << side << " (" << h.vertex_count << " vertices, detected in " << detected
                << " frames)";
    }
    std::cout << (b.ground_truth ? ", ground truth" : "") << "\n";
  });
}

}  // namespace copvk::cli
