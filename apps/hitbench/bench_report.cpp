#include "hitbench/bench_report.h"

#include <cstdio>
#include <functional>
#include <map>
#include <optional>

#include "eval/eval_report.h"
#include "eval/metric_summary.h"

namespace copvk::hitbench {
namespace {

using Summaries = std::vector<eval::MetricSummary>;
using Metric = std::function<std::optional<double>(const eval::MetricSummary&)>;

std::string cell(const std::optional<double>& v, double factor, const char* format) {
  if (!v) return "–";
  char text[32];
  std::snprintf(text, sizeof text, format, *v * factor);
  return text;
}

const eval::MetricSummary* find(const Summaries& s, const std::string& group) {
  for (const auto& m : s)
    if (m.group == group) return &m;
  return nullptr;
}

// Rows: the groups of the first method's summaries that `keep` accepts; a column per method.
std::string metric_table(const std::string& title, const std::vector<MethodResult>& methods,
                         const std::vector<Summaries>& summaries, const Metric& metric,
                         double factor, const char* format,
                         const std::function<bool(const std::string&)>& keep) {
  std::string out = "### " + title + "\n\n| segments | n |";
  for (const auto& m : methods) out += " " + m.method + " |";
  out += "\n|---|---|";
  for (std::size_t i = 0; i < methods.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& row : summaries.front()) {
    if (!keep(row.group)) continue;
    out += "| " + row.group + " | " + std::to_string(row.segments) + " |";
    for (const auto& s : summaries) {
      const eval::MetricSummary* m = find(s, row.group);
      out += " " + (m ? cell(metric(*m), factor, format) : std::string("–")) + " |";
    }
    out += "\n";
  }
  return out + "\n";
}

bool is_type(const std::string& g) {
  return g == "all" || g == "static" || g == "unstable" || g == "stable";
}

std::optional<double> mean_seconds(const std::vector<SegmentTime>& times,
                                   std::optional<hit::SegmentType> type) {
  double sum = 0;
  std::size_t n = 0;
  for (const SegmentTime& t : times)
    if (!type || t.type == *type) sum += t.seconds, ++n;
  return n ? std::optional<double>(sum / double(n)) : std::nullopt;
}

const MethodResult* method(const std::vector<MethodResult>& methods, const std::string& name) {
  for (const auto& m : methods)
    if (m.method == name) return &m;
  return nullptr;
}

// Percentages of the segments of `type` (all where none) whose choice succeeded, and whose
// best initialisation did.
std::optional<std::pair<double, double>> choice_rates(const std::vector<SegmentChoice>& choices,
                                                      std::optional<hit::SegmentType> type) {
  std::size_t n = 0, chosen = 0, best = 0;
  for (const SegmentChoice& c : choices) {
    if (type && c.type != *type) continue;
    ++n;
    chosen += c.chosen_success;
    best += c.best_success;
  }
  if (n == 0) return std::nullopt;
  return std::pair{100.0 * double(chosen) / double(n), 100.0 * double(best) / double(n)};
}

constexpr std::pair<const char*, std::optional<hit::SegmentType>> kTypeRows[] = {
    {"all", std::nullopt},
    {"static", hit::SegmentType::Static},
    {"unstable", hit::SegmentType::Unstable},
    {"stable", hit::SegmentType::Stable}};

std::string choice_table(const std::vector<MethodResult>& methods) {
  std::string out =
      "## The choice against the optimisation\n\nADD@10 % (%) over the optimised frames of the "
      "chosen initialisation / of the best initialisation of each segment (the one nearest the "
      "truth): where the second is higher, choosing missed results the optimisation reached.\n\n"
      "| segments |";
  for (const auto& m : methods) out += " " + m.method + " |";
  out += "\n|---|";
  for (std::size_t i = 0; i < methods.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& [name, type] : kTypeRows) {
    out.append("| ").append(name).append(" |");
    for (const auto& m : methods) {
      const auto rates = choice_rates(m.choices, type);
      char text[48] = "–";
      if (rates) std::snprintf(text, sizeof text, "%.1f / %.1f", rates->first, rates->second);
      out.append(" ").append(text).append(" |");
    }
    out += "\n";
  }
  return out + "\n";
}

}  // namespace

std::vector<SegmentChoice> segment_choices(const std::vector<hit::Segment>& segments,
                                           const std::vector<results::SegmentReport>& reports,
                                           double diameter_m) {
  std::vector<SegmentChoice> out;
  for (std::size_t s = 0; s < reports.size() && s < segments.size(); ++s) {
    const auto& inits = reports[s].initialisations;
    if (reports[s].chosen >= inits.size() || !inits[reports[s].chosen].ground_truth_add_m) continue;
    SegmentChoice c;
    c.type = segments[s].type;
    const double threshold = eval::kAddThresholds[2] * diameter_m;
    c.chosen_success = *inits[reports[s].chosen].ground_truth_add_m < threshold;
    for (const auto& i : inits)
      if (i.ground_truth_add_m && *i.ground_truth_add_m < threshold) c.best_success = true;
    out.push_back(c);
  }
  return out;
}

std::string bench_markdown(const std::vector<BenchHit>& hits,
                           const std::vector<MethodResult>& methods, const std::string& settings) {
  std::vector<Summaries> summaries;
  for (const auto& m : methods) summaries.push_back(eval::summarise_runs(m.runs));
  std::string out = "# copvk hitbench\n\n" + settings + "\n\n## Timelines\n\n";
  out += "| timeline | category | object | segments |\n|---|---|---|---|\n";
  for (const BenchHit& h : hits)
    out += "| " + h.name + " | " + h.category + " | " + h.object + " | " + h.timeline + " |\n";
  const Metric add10 = [](const eval::MetricSummary& s) { return s.add_success[2]; };
  const Metric add5 = [](const eval::MetricSummary& s) { return s.add_success[1]; };
  const Metric add = [](const eval::MetricSummary& s) { return s.add_m; };
  const Metric sca_add = [](const eval::MetricSummary& s) { return s.sca_add; };
  const Metric sca_iou = [](const eval::MetricSummary& s) { return s.sca_iou_80; };
  const Metric iou = [](const eval::MetricSummary& s) { return s.iou; };
  out += "\n## Per segment type (the shape of the paper's Table 4)\n\n";
  out += metric_table("ADD@10% (%)", methods, summaries, add10, 100, "%.1f", is_type);
  out += metric_table("ADD@5% (%)", methods, summaries, add5, 100, "%.1f", is_type);
  out += metric_table("ADD (cm, mean)", methods, summaries, add, 100, "%.2f", is_type);
  out += metric_table("SCA-ADD (%)", methods, summaries, sca_add, 100, "%.1f", is_type);
  out += metric_table("SCA-IoU@0.8 (%)", methods, summaries, sca_iou, 100, "%.1f", is_type);
  out += metric_table("IoU (%)", methods, summaries, iou, 100, "%.1f", is_type);
  const auto per_category = [](const std::string& g) { return !is_type(g); };
  out += "## Per category and segment type (the shape of the paper's Table 2)\n\n";
  out += metric_table("ADD@10% (%)", methods, summaries, add10, 100, "%.1f", per_category);
  out += metric_table("SCA-ADD (%)", methods, summaries, sca_add, 100, "%.1f", per_category);
  out += metric_table("SCA-IoU@0.8 (%)", methods, summaries, sca_iou, 100, "%.1f", per_category);
  out += metric_table("IoU (%)", methods, summaries, iou, 100, "%.1f", per_category);

  const MethodResult* cop = method(methods, "cop");
  const MethodResult* noprop = method(methods, "cop-noprop");
  if (cop && noprop) {
    std::vector<MethodResult> pair{*noprop, *cop};
    std::vector<Summaries> pair_summaries{eval::summarise_runs(noprop->runs),
                                          eval::summarise_runs(cop->runs)};
    out += "## Propagation (the shape of the paper's Table 5)\n\n";
    out += metric_table("ADD@10% (%)", pair, pair_summaries, add10, 100, "%.1f", is_type);
    out += metric_table("ADD (cm, mean)", pair, pair_summaries, add, 100, "%.2f", is_type);
  }

  out += choice_table(methods);

  out +=
      "## Wall time per segment (s, every visit of a segment included)\n\n| method | all |"
      " static | unstable | stable |\n|---|---|---|---|---|\n";
  for (const auto& m : methods) {
    out += "| " + m.method + " | " + cell(mean_seconds(m.times, std::nullopt), 1, "%.1f");
    for (auto t : {hit::SegmentType::Static, hit::SegmentType::Unstable, hit::SegmentType::Stable})
      out += " | " + cell(mean_seconds(m.times, t), 1, "%.1f");
    out += " |\n";
  }
  return out;
}

nlohmann::json bench_json(const std::vector<BenchHit>& hits,
                          const std::vector<MethodResult>& methods,
                          const nlohmann::json& settings) {
  nlohmann::json h = nlohmann::json::array();
  for (const BenchHit& b : hits)
    h.push_back({{"name", b.name},
                 {"category", b.category},
                 {"seed", b.seed},
                 {"object", b.object},
                 {"timeline", b.timeline},
                 {"bundle", b.bundle.string()}});
  nlohmann::json m = nlohmann::json::object();
  for (const MethodResult& r : methods) {
    const auto seconds = mean_seconds(r.times, std::nullopt);
    nlohmann::json choices = nlohmann::json::object();
    for (const auto& [name, type] : kTypeRows)
      if (const auto rates = choice_rates(r.choices, type))
        choices[name] = {{"chosen_add10_percent", rates->first},
                         {"best_add10_percent", rates->second}};
    m[r.method] = {{"seconds_per_segment", seconds ? nlohmann::json(*seconds) : nullptr},
                   {"choice", choices},
                   {"eval", eval::eval_json(r.runs, eval::summarise_runs(r.runs))}};
  }
  return {{"copvk_hitbench", 1}, {"settings", settings}, {"hits", h}, {"methods", m}};
}

}  // namespace copvk::hitbench
