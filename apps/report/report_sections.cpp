#include "report/report_sections.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "report/svg_chart.h"
#include "report/thumbnail.h"

namespace copvk::report {
namespace {

const std::map<std::string, std::string> kTypeColour = {
    {"static", "#7f8fa6"}, {"unstable", "#e1a23b"}, {"stable", "#4caf50"}};

std::string colour_of(const std::string& type) {
  const auto it = kTypeColour.find(type);
  return it == kTypeColour.end() ? "#bbb" : it->second;
}

std::string fixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string exact(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A metric's cell: shown as value x scale to `decimals`, the exact value in data-value.
std::string cell(const std::optional<double>& v, const std::string& key, double scale,
                 int decimals) {
  if (!v) return "<td data-key=\"" + key + "\" data-value=\"null\">–</td>";
  return "<td data-key=\"" + key + "\" data-value=\"" + exact(*v) + "\">" +
         fixed(*v * scale, decimals) + "</td>";
}

std::string text_cell(const std::string& text) { return "<td>" + escape_xml(text) + "</td>"; }

std::optional<double> as_rate(const std::optional<std::array<bool, 3>>& success, int k) {
  if (!success) return std::nullopt;
  return (*success)[k] ? 1.0 : 0.0;
}

std::string strip(const RunRecord& run) {
  std::vector<Span> spans;
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < run.segments.size(); ++i) {
    const results::SegmentReport& s = run.segments[i];
    spans.push_back(
        {double(s.first), double(s.last), colour_of(s.type), std::to_string(i) + " " + s.type});
    lo = i == 0 ? double(s.first) : std::min(lo, double(s.first));
    hi = i == 0 ? double(s.last) : std::max(hi, double(s.last));
  }
  return span_strip_svg(spans, lo, hi);
}

std::string frame_charts(const RunRecord& run) {
  if (!run.metrics || run.metrics->frames.empty()) return "<p>No per-frame metrics.</p>";
  Chart add, iou;
  add.title = "ADD per frame";
  iou.title = "IoU per frame";
  add.x_label = iou.x_label = "frame";
  add.y_label = "ADD cm";
  iou.y_label = "IoU %";
  iou.y_min = 0;
  iou.y_max = 100;
  // One line per segment, in its type's colour.
  std::map<std::size_t, std::pair<Series, Series>> by_segment;
  for (const eval::FrameMetrics& f : run.metrics->frames) {
    auto& [a, i] = by_segment[f.segment];
    const std::string type =
        f.segment < run.segments.size() ? run.segments[f.segment].type : std::string();
    a.colour = i.colour = colour_of(type);
    a.width = i.width = 2;
    a.label = i.label = "segment " + std::to_string(f.segment) + " (" + type + ")";
    a.x.push_back(double(f.frame));
    a.y.push_back(f.add_m ? 100 * *f.add_m : NAN);
    i.x.push_back(double(f.frame));
    i.y.push_back(f.iou ? 100 * *f.iou : NAN);
  }
  bool any_add = false;
  for (auto& [segment, pair] : by_segment) {
    any_add |= std::any_of(pair.first.y.begin(), pair.first.y.end(),
                           [](double v) { return std::isfinite(v); });
    add.series.push_back(pair.first);
    iou.series.push_back(pair.second);
  }
  add.y_min = 0;
  add.y_rules.push_back({10 * run.metrics->diameter_m, "ADD@10 %"});
  return (any_add ? line_chart_svg(add) : std::string()) + line_chart_svg(iou);
}

std::string energy_charts(const RunRecord& run) {
  std::string html;
  for (std::size_t si = 0; si < run.segments.size(); ++si) {
    const results::SegmentReport& s = run.segments[si];
    Chart c;
    c.title = "segment " + std::to_string(si) + " (" + s.type + "), " +
              std::to_string(s.initialisations.size()) + " starts";
    c.x_label = "step";
    c.y_label = "energy";
    c.width = 420;
    c.height = 180;
    double lo = INFINITY, hi = 0;
    for (std::size_t k = 0; k < s.initialisations.size(); ++k) {
      const results::InitialisationReport& init = s.initialisations[k];
      Series series;
      for (std::size_t step = 0; step < init.energy_trace.size(); ++step) {
        series.x.push_back(double(step + 1));
        series.y.push_back(init.energy_trace[step]);
        if (init.energy_trace[step] > 0) {
          lo = std::min(lo, double(init.energy_trace[step]));
          hi = std::max(hi, double(init.energy_trace[step]));
        }
      }
      series.label = init.source;
      if (k == s.chosen) {
        series.colour = colour_of(s.type);
        series.width = 2.5;
        series.label += " (chosen)";
      } else {
        series.colour = "#c8c8c8";
      }
      c.series.push_back(std::move(series));
    }
    // The chosen start drawn last, on top.
    std::rotate(c.series.begin() + long(s.chosen), c.series.begin() + long(s.chosen) + 1,
                c.series.end());
    c.log_y = hi > 50 * lo;
    html += line_chart_svg(c);
  }
  return html;
}

std::string filmstrip(const RunRecord& run, int thumbnails) {
  if (run.overlays.empty() || thumbnails <= 0) return "<p>No overlays.</p>";
  const std::size_t n = std::min<std::size_t>(std::size_t(thumbnails), run.overlays.size());
  std::string html = "<div class=\"filmstrip\">";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n == 1 ? 0 : k * (run.overlays.size() - 1) / (n - 1);
    const auto& [frame, file] = run.overlays[i];
    html += "<figure><img alt=\"frame " + std::to_string(frame) + "\" src=\"" +
            png_thumbnail_data_uri(file, 240) + "\"><figcaption>frame " + std::to_string(frame) +
            "</figcaption></figure>";
  }
  return html + "</div>";
}

std::string segment_table(const RunRecord& run) {
  std::string html =
      "<table class=\"segments\"><tr><th>segment</th><th>type</th><th>frames</th>"
      "<th>starts</th><th>chosen</th><th>why</th><th>ADD cm</th><th>ADD@10 %</th>"
      "<th>IoU %</th><th>SCA %</th></tr>";
  for (std::size_t si = 0; si < run.segments.size(); ++si) {
    const results::SegmentReport& s = run.segments[si];
    const eval::SegmentMetrics* m =
        run.metrics && si < run.metrics->segments.size() ? &run.metrics->segments[si] : nullptr;
    html += "<tr data-run=\"" + escape_xml(run.metrics ? run.metrics->name : run.name) +
            "\" data-segment=\"" + std::to_string(si) + "\">";
    html += "<td>" + std::to_string(si) +
            "</td><td><span class=\"swatch\" style=\"background:" + colour_of(s.type) +
            "\"></span>" + escape_xml(s.type) + "</td>";
    html += text_cell(std::to_string(s.first) + "–" + std::to_string(s.last));
    html += text_cell(std::to_string(s.initialisations.size()));
    html += text_cell(s.initialisations[s.chosen].source);
    html += text_cell(s.reason);
    html += cell(m ? m->add_m : std::nullopt, "add_m", 100, 2);
    html += cell(m ? as_rate(m->add_success, 2) : std::nullopt, "add_success.2", 100, 0);
    html += cell(m ? m->iou : std::nullopt, "iou", 100, 1);
    html += cell(m ? m->sca : std::nullopt, "sca", 100, 1);
    html += "</tr>";
  }
  return html + "</table>";
}

}  // namespace

std::string summary_section(const std::vector<eval::MetricSummary>& summaries) {
  std::string html =
      "<section id=\"summary\"><h2>Summary</h2><p>Means over segments, each counting once "
      "(docs/method.md, \"Metrics\").</p><table id=\"summaries\"><tr><th>group</th>"
      "<th>segments</th><th>ADD cm</th><th>ADD@1 %</th><th>ADD@5 %</th><th>ADD@10 %</th>"
      "<th>rot deg</th><th>trans cm</th><th>IoU %</th><th>SCA %</th></tr>";
  for (const eval::MetricSummary& s : summaries) {
    html += "<tr data-group=\"" + escape_xml(s.group) + "\">" + text_cell(s.group) +
            "<td data-key=\"segments\" data-value=\"" + std::to_string(s.segments) + "\">" +
            std::to_string(s.segments) + "</td>";
    html += cell(s.add_m, "add_m", 100, 2);
    for (int k = 0; k < 3; ++k)
      html += cell(s.add_success[k], "add_success." + std::to_string(k), 100, 1);
    html += cell(s.rotation_deg, "rotation_deg", 1, 2);
    html += cell(s.translation_cm, "translation_cm", 1, 2);
    html += cell(s.iou, "iou", 100, 1);
    html += cell(s.sca, "sca", 100, 1);
    html += "</tr>";
  }
  return html + "</table></section>";
}

std::string run_section(const RunRecord& run, int thumbnails) {
  std::string html = "<section class=\"run\" data-run=\"" + escape_xml(run.name) + "\"><h2>" +
                     escape_xml(run.name);
  if (run.metrics)
    html += " <small>" +
            escape_xml(run.metrics->name == run.name ? "" : run.metrics->name + " · ") +
            escape_xml(run.metrics->category) + "</small>";
  html += "</h2><p class=\"meta\">";
  if (run.bundle) html += "bundle " + escape_xml(run.bundle->string()) + " · ";
  if (run.run.is_object()) {
    html += "copvk " + escape_xml(run.run.value("version", "?")) + " on " +
            escape_xml(run.run.value("device", "?"));
    if (run.run.contains("settings") && run.run["settings"].is_object())
      html += " · method " + escape_xml(run.run["settings"].value("method", "?"));
  }
  html += "</p>" + strip(run) + "<h3>Per frame</h3>" + frame_charts(run) +
          "<h3>Every start's energy over its steps</h3><p class=\"meta\">In grey every start "
          "of every visit, in colour the chosen one (its name in the table below).</p>"
          "<div class=\"energies\">" +
          energy_charts(run) + "</div><h3>Overlays</h3>" + filmstrip(run, thumbnails) +
          "<h3>Segments</h3>" + segment_table(run) + "</section>";
  return html;
}

}  // namespace copvk::report
