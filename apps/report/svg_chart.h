#pragma once
// Inline SVG drawn by copvk for the report: line charts with axes and ticks, and a strip of
// coloured spans (a timeline's segments). No script, no external resource.
#include <optional>
#include <string>
#include <vector>

namespace copvk::report {

struct Series {
  std::vector<double> x, y;  // same length; non-finite y values break the line
  std::string colour = "#888";
  double width = 1;
  std::string label;  // shown in a <title> on hover
};

struct Chart {
  std::string title, x_label, y_label;
  double width = 640, height = 200;
  bool log_y = false;                  // a log10 axis (values <= 0 are left out)
  std::optional<double> y_min, y_max;  // else from the data
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> y_rules;  // dashed horizontal lines, labelled
};

std::string line_chart_svg(const Chart& chart);

struct Span {
  double from = 0, to = 0;  // x range, inclusive of both ends' units
  std::string colour, label;
};

// Spans over [x_min, x_max + 1) in one row, each labelled where it is wide enough.
std::string span_strip_svg(const std::vector<Span>& spans, double x_min, double x_max,
                           double width = 640, double height = 36);

// Text made safe inside HTML and SVG elements and attributes.
std::string escape_xml(const std::string& text);

}  // namespace copvk::report
