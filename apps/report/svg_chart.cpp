#include "report/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace copvk::report {
namespace {

constexpr double kLeft = 56, kRight = 12, kTop = 22, kBottom = 34;

std::string number(double v, int precision = 4) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", precision, v);
  return text;
}

// About five round tick values over [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5, magnitude = std::pow(10, std::floor(std::log10(raw)));
  const double step = magnitude * (raw / magnitude >= 5 ? 5 : raw / magnitude >= 2 ? 2 : 1);
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step)
    out.push_back(std::abs(t) < 1e-12 * span ? 0 : t);
  return out;
}

// Ticks of a log10 axis over [lo, hi] (in log10 units): 1, 2 and 5 times the powers of ten
// inside it, only the powers where those are many, linear ticks where a decade is too wide.
std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> out;
  for (double k = std::floor(lo); k <= std::ceil(hi); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double t = k + std::log10(m);
      if (t >= lo - 1e-9 && t <= hi + 1e-9) out.push_back(t);
    }
  if (out.size() > 8)
    out.erase(std::remove_if(out.begin(), out.end(),
                             [](double t) { return std::abs(t - std::round(t)) > 1e-9; }),
              out.end());
  if (out.size() < 2) {
    out.clear();
    for (double v : ticks(std::pow(10, lo), std::pow(10, hi)))
      if (v > 0) out.push_back(std::log10(v));
  }
  return out;
}

}  // namespace

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string line_chart_svg(const Chart& c) {
  const auto ty = [&](double y) { return c.log_y ? std::log10(y) : y; };
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const Series& s : c.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (c.log_y && s.y[i] <= 0)) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, ty(s.y[i]));
      y_hi = std::max(y_hi, ty(s.y[i]));
    }
  for (const auto& [y, label] : c.y_rules)
    if (!c.log_y || y > 0) {
      y_lo = std::min(y_lo, ty(y));
      y_hi = std::max(y_hi, ty(y));
    }
  if (c.y_min) y_lo = ty(*c.y_min);
  if (c.y_max) y_hi = ty(*c.y_max);
  const bool empty = !(x_lo <= x_hi) || !(y_lo <= y_hi);
  if (empty) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (x_hi == x_lo) x_hi = x_lo + 1;
  if (y_hi == y_lo) y_lo -= 0.5, y_hi += 0.5;
  const double pw = c.width - kLeft - kRight, ph = c.height - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (x - x_lo) / (x_hi - x_lo) * pw; };
  const auto py = [&](double y) { return kTop + (1 - (y - y_lo) / (y_hi - y_lo)) * ph; };

  std::string svg = "<svg class=\"chart\" width=\"" + number(c.width) + "\" height=\"" +
                    number(c.height) + "\" viewBox=\"0 0 " + number(c.width) + " " +
                    number(c.height) + "\" role=\"img\"><title>" + escape_xml(c.title) + "</title>";
  svg += "<text x=\"" + number(kLeft) + "\" y=\"14\" class=\"chart-title\">" + escape_xml(c.title) +
         "</text>";
  svg += "<rect x=\"" + number(kLeft) + "\" y=\"" + number(kTop) + "\" width=\"" + number(pw) +
         "\" height=\"" + number(ph) + "\" class=\"plot\"/>";
  for (double t : c.log_y ? log_ticks(y_lo, y_hi) : ticks(y_lo, y_hi)) {
    const std::string label = c.log_y ? number(std::pow(10, t), 3) : number(t, 4);
    svg += "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kLeft + pw) + "\" y1=\"" +
           number(py(t)) + "\" y2=\"" + number(py(t)) + "\" class=\"grid\"/><text x=\"" +
           number(kLeft - 4) + "\" y=\"" + number(py(t) + 4) + "\" class=\"tick\" " +
           "text-anchor=\"end\">" + label + "</text>";
  }
  for (double t : ticks(x_lo, x_hi))
    svg += "<text x=\"" + number(px(t)) + "\" y=\"" + number(kTop + ph + 14) +
           "\" class=\"tick\" text-anchor=\"middle\">" + number(t, 6) + "</text>";
  svg += "<text x=\"" + number(kLeft + pw / 2) + "\" y=\"" + number(c.height - 4) +
         "\" class=\"axis\" text-anchor=\"middle\">" + escape_xml(c.x_label) + "</text>";
  svg += "<text x=\"12\" y=\"" + number(kTop + ph / 2) + "\" class=\"axis\" " +
         "text-anchor=\"middle\" transform=\"rotate(-90 12 " + number(kTop + ph / 2) + ")\">" +
         escape_xml(c.y_label) + "</text>";
  for (const auto& [y, label] : c.y_rules) {
    if (c.log_y && y <= 0) continue;
    svg += "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kLeft + pw) + "\" y1=\"" +
           number(py(ty(y))) + "\" y2=\"" + number(py(ty(y))) + "\" class=\"rule\"/><text x=\"" +
           number(kLeft + pw - 4) + "\" y=\"" + number(py(ty(y)) - 3) +
           "\" class=\"tick\" text-anchor=\"end\">" + escape_xml(label) + "</text>";
  }
  for (const Series& s : c.series) {
    std::string path;
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (c.log_y && s.y[i] <= 0)) {
        pen_down = false;
        continue;
      }
      path += (pen_down ? " L" : " M") + number(px(s.x[i]), 6) + " " + number(py(ty(s.y[i])), 6);
      pen_down = true;
    }
    if (path.empty()) continue;
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"" +
           number(s.width) + "\"><title>" + escape_xml(s.label) + "</title></path>";
  }
  if (empty)
    svg += "<text x=\"" + number(kLeft + pw / 2) + "\" y=\"" + number(kTop + ph / 2) +
           "\" class=\"tick\" text-anchor=\"middle\">no data</text>";
  return svg + "</svg>";
}

std::string span_strip_svg(const std::vector<Span>& spans, double x_min, double x_max, double width,
                           double height) {
  const double pw = width - kLeft - kRight, range = std::max(1.0, x_max + 1 - x_min);
  const auto px = [&](double x) { return kLeft + (x - x_min) / range * pw; };
  std::string svg = "<svg class=\"strip\" width=\"" + number(width) + "\" height=\"" +
                    number(height) + "\" viewBox=\"0 0 " + number(width) + " " + number(height) +
                    "\" role=\"img\"><title>segments over frames</title>";
  for (const Span& s : spans) {
    const double x0 = px(s.from), x1 = px(s.to + 1);
    svg += "<rect x=\"" + number(x0, 6) + "\" y=\"2\" width=\"" + number(x1 - x0, 6) +
           "\" height=\"" + number(height - 18) + "\" fill=\"" + s.colour +
           "\" stroke=\"#fff\"><title>" + escape_xml(s.label) + "</title></rect>";
    if (x1 - x0 > 7.0 * double(s.label.size()))
      svg += "<text x=\"" + number((x0 + x1) / 2, 6) + "\" y=\"" + number(height / 2 - 4) +
             "\" class=\"span-label\" text-anchor=\"middle\">" + escape_xml(s.label) + "</text>";
  }
  for (double t : ticks(x_min, x_max))
    svg += "<text x=\"" + number(px(t), 6) + "\" y=\"" + number(height - 3) +
           "\" class=\"tick\" text-anchor=\"middle\">" + number(t, 6) + "</text>";
  return svg + "</svg>";
}

}  // namespace copvk::report
