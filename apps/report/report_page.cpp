#include "report/report_page.h"

#include "report/report_sections.h"
#include "report/svg_chart.h"

namespace copvk::report {
namespace {

constexpr const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 24px auto; max-width: 1280px;
       color: #222; background: #fff; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 32px; } h3 { font-size: 15px; }
small, .meta { color: #666; }
table { border-collapse: collapse; margin: 8px 0; }
th, td { border-bottom: 1px solid #ddd; padding: 3px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 4px; }
.legend span { margin-right: 14px; }
svg { display: block; margin: 6px 0; }
.energies svg { display: inline-block; margin-right: 8px; }
.plot { fill: #fafafa; stroke: #ccc; }
.grid { stroke: #eee; } .rule { stroke: #c33; stroke-dasharray: 4 3; }
.tick { font-size: 10px; fill: #555; } .axis { font-size: 11px; fill: #333; }
.chart-title { font-size: 12px; fill: #222; } .span-label { font-size: 11px; fill: #fff; }
.filmstrip { display: flex; flex-wrap: wrap; gap: 6px; }
.filmstrip figure { margin: 0; } .filmstrip img { display: block; border: 1px solid #ccc; }
figcaption { font-size: 11px; color: #555; }
)";

}  // namespace

std::string report_html(const std::vector<RunRecord>& runs,
                        const std::vector<eval::MetricSummary>& summaries,
                        const PageOptions& options) {
  std::string html = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
                     escape_xml(options.title) + "</title><style>" + kStyle +
                     "</style></head><body><h1>" + escape_xml(options.title) + "</h1>";
  html += "<p class=\"meta\">" + std::to_string(runs.size()) + " run" +
          (runs.size() == 1 ? "" : "s") + ", written by " + escape_xml(options.generator) +
          ". Segment types: <span class=\"legend\"><span><span class=\"swatch\" "
          "style=\"background:#7f8fa6\"></span>static</span><span><span class=\"swatch\" "
          "style=\"background:#e1a23b\"></span>unstable</span><span><span class=\"swatch\" "
          "style=\"background:#4caf50\"></span>stable</span></span></p>";
  if (!summaries.empty()) html += summary_section(summaries);
  for (const RunRecord& run : runs) html += run_section(run, options.thumbnails);
  return html + "</body></html>\n";
}

}  // namespace copvk::report
