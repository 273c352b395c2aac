#pragma once
// `copvk eval`'s outputs: a table for people and JSON for programs.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "eval/metric_summary.h"
#include "eval/run_metrics.h"

namespace copvk::eval {

// Per run its segments, then each summary. Percentages for rates, SCA products and IoU.
std::string eval_table(std::span<const RunMetrics> runs,
                       const std::vector<MetricSummary>& summaries);

// {"copvk_eval": 1, "add_thresholds", "runs": [{"name", "category", "diameter_m",
//  "diameter_source", "symmetries", "segments": [...]}], "summaries": [...]}: fractions,
// metres and degrees as computed; null where a metric is undefined.
nlohmann::json eval_json(std::span<const RunMetrics> runs,
                         const std::vector<MetricSummary>& summaries);

}  // namespace copvk::eval
