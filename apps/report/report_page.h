#pragma once
// `copvk report`'s page: one self-contained HTML file (inline CSS and SVG, images as data:
// URIs, no script, nothing fetched) over one or more runs.
#include <string>
#include <vector>

#include "eval/metric_summary.h"
#include "report/run_record.h"

namespace copvk::report {

struct PageOptions {
  std::string title = "copvk report";
  std::string generator;  // "copvk 0.1.0", shown in the header
  int thumbnails = 8;     // overlays per run in the filmstrip
};

std::string report_html(const std::vector<RunRecord>& runs,
                        const std::vector<eval::MetricSummary>& summaries,
                        const PageOptions& options);

}  // namespace copvk::report
