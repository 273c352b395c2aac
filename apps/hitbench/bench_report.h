#pragma once
// `copvk hitbench`'s tables: every method on the same timelines, measured as the paper's
// Tables 2, 4 and 5 report it (per category and segment type, per segment type, with and
// without propagation), and the wall time per segment.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/run_metrics.h"
#include "hit/bundle.h"
#include "hitbench/bench_set.h"
#include "results/run_files.h"

namespace copvk::hitbench {

struct SegmentTime {
  hit::SegmentType type = hit::SegmentType::Static;
  double seconds = 0;
};

// Whether a segment's chosen initialisation, and whether any of its initialisations, ended
// within ADD@10 % of the truth (over the optimised frames): a miss of the first but not the
// second is the choice's, a miss of both the optimisation's.
struct SegmentChoice {
  hit::SegmentType type = hit::SegmentType::Static;
  bool chosen_success = false, best_success = false;
};

struct MethodResult {
  std::string method;                  // "cop", "dynamic", ...
  std::vector<eval::RunMetrics> runs;  // one per hit, in the set's order
  std::vector<SegmentTime> times;      // every segment of every hit
  std::vector<SegmentChoice> choices;  // every segment whose initialisations have an ADD
};

// The choices of one run's segments from its reports (InitialisationReport::ground_truth_add_m);
// segments without that are left out.
std::vector<SegmentChoice> segment_choices(const std::vector<hit::Segment>& segments,
                                           const std::vector<results::SegmentReport>& reports,
                                           double diameter_m);

// Markdown. `settings`: a line naming what was run (printed under the title).
std::string bench_markdown(const std::vector<BenchHit>& hits,
                           const std::vector<MethodResult>& methods, const std::string& settings);

// {"copvk_hitbench": 1, "settings", "hits": [...], "methods": {NAME: {"seconds_per_segment",
//  "eval": copvk eval's JSON}}}.
nlohmann::json bench_json(const std::vector<BenchHit>& hits,
                          const std::vector<MethodResult>& methods, const nlohmann::json& settings);

}  // namespace copvk::hitbench
