#pragma once
// The report's parts as HTML fragments: the summary tables over every run, and one run's
// section (segment strip, per-frame ADD and IoU, every start's energy, filmstrip, table).
// Every number shown from `copvk eval`'s metrics carries the exact value in data-value and its
// eval.json key in data-key, so a test can hold the page to eval.json.
#include <string>
#include <vector>

#include "eval/metric_summary.h"
#include "report/run_record.h"

namespace copvk::report {

std::string summary_section(const std::vector<eval::MetricSummary>& summaries);
std::string run_section(const RunRecord& run, int thumbnails);

}  // namespace copvk::report
