#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "hit/published_timelines.h"
#include "io/atomic_file.h"

namespace copvk::cli {

namespace {

std::string label(const hit::TimelineSegment& s) {
  std::string l = hit::segment_type_name(s.type);
  if (s.type != hit::SegmentType::Static)
    l += "(" + (s.hand ? *s.hand + (s.hand_inferred ? "*" : "") : std::string("?")) + ")";
  return l;
}

}  // namespace

void add_timelines_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "timelines",
      "Read a published EPIC-HIT / HOT3D-HIT timeline file and print copvk's segments");
  auto file = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "Timeline file (JSON list of timelines)")->required();
  cmd->add_option("--json", *json_out, "Also write the segment lists as JSON to this file");
  cmd->callback([file, json_out] {
    hit::TimelineAdjustments adj;
    const auto timelines = hit::read_published_timelines(*file, &adj);
    std::map<std::string, std::size_t> counts;
    nlohmann::json out = nlohmann::json::array();
    for (const auto& t : timelines) {
      std::cout << t.name << " (" << t.category << ", frames " << t.total_start << "-"
                << t.total_end << "):";
      nlohmann::json segments = nlohmann::json::array();
      for (const auto& s : t.segments) {
        std::cout << " " << label(s) << " " << s.first << "-" << s.last;
        ++counts[hit::segment_type_name(s.type)];
        segments.push_back({{"type", hit::segment_type_name(s.type)},
                            {"first", s.first},
                            {"last", s.last},
                            {"hand", s.hand ? nlohmann::json(*s.hand) : nlohmann::json(nullptr)},
                            {"hand_inferred", s.hand_inferred}});
      }
      std::cout << "\n";
      out.push_back({{"name", t.name}, {"category", t.category}, {"segments", segments}});
    }
    std::cout << timelines.size() << " timelines: " << counts["static"] << " static, "
              << counts["unstable"] << " unstable, " << counts["stable"] << " stable segments\n"
              << "rules applied: " << adj.inverted_dropped << " inverted dropped, "
              << adj.contained_dropped << " contained in the previous dropped, "
              << adj.overlaps_trimmed << " overlaps trimmed to a shared frame, " << adj.gaps
              << " gaps, " << adj.hands_inferred << " hands taken from a neighbouring grasp (*), "
              << adj.hands_unknown << " hands unknown (?)\n";
    if (!json_out->empty()) io::write_text_file_atomic(*json_out, out.dump(1) + "\n");
  });
}

}  // namespace copvk::cli
