#pragma once
// `copvk eval`'s outputs: a table for people and JSON for programs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/metric_summary.h"
#include "eval/run_metrics.h"

namespace copvk::eval {

// Per segment, then each summary. Percentages for rates, SCA products and IoU.
std::string eval_table(const RunMetrics& run, const std::vector<MetricSummary>& summaries);

// {"copvk_eval": 1, "name", "category", "diameter_m", "diameter_source", "symmetries",
//  "add_thresholds", "segments": [...], "summaries": [...]}: fractions, metres and degrees as
// computed; null where a metric is undefined.
nlohmann::json eval_json(const RunMetrics& run, const std::vector<MetricSummary>& summaries);

}  // namespace copvk::eval
