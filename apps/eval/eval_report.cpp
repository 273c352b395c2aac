#include "eval/eval_report.h"

#include <cstdio>

namespace copvk::eval {
namespace {

std::string cell(const std::optional<double>& v, double factor, const char* format) {
  if (!v) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *v * factor);
  return text;
}

std::string row(const std::vector<std::string>& cells, const std::vector<int>& widths) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int pad = widths[i] - int(cells[i].size());
    if (i == 0)
      out += cells[i] + std::string(std::size_t(std::max(pad, 0)), ' ');
    else
      out += std::string(std::size_t(std::max(pad, 0)) + 1, ' ') + cells[i];
  }
  return out + "\n";
}

nlohmann::json value(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string describe(const SegmentMetrics& m) {
  std::string s = std::to_string(m.index) + " " + hit::segment_type_name(m.type);
  if (m.hand) s += "(" + *m.hand + ")";
  return s + " " + std::to_string(m.first) + "-" + std::to_string(m.last);
}

std::optional<double> success(const SegmentMetrics& m, std::size_t k) {
  if (!m.add_success) return std::nullopt;
  return double((*m.add_success)[k]);
}

nlohmann::json run_json(const RunMetrics& run) {
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentMetrics& m : run.segments) {
    nlohmann::json s = {{"index", m.index},
                        {"type", hit::segment_type_name(m.type)},
                        {"hand", m.hand ? nlohmann::json(*m.hand) : nlohmann::json(nullptr)},
                        {"first", m.first},
                        {"last", m.last},
                        {"frames", m.frames},
                        {"pose_frames", m.pose_frames},
                        {"add_m", value(m.add_m)},
                        {"add_plain_m", value(m.add_plain_m)},
                        {"rotation_deg", value(m.rotation_deg)},
                        {"translation_cm", value(m.translation_cm)},
                        {"iou", value(m.iou)},
                        {"sca", value(m.sca)},
                        {"sca_ground_truth", value(m.sca_ground_truth)},
                        {"sca_add", value(m.sca_add)},
                        {"sca_iou_0.8", value(m.sca_iou_80)},
                        {"sca_iou_0.6", value(m.sca_iou_60)}};
    s["add_success"] = m.add_success ? nlohmann::json(*m.add_success) : nlohmann::json(nullptr);
    segments.push_back(s);
  }
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameMetrics& f : run.frames)
    frames.push_back({{"frame", f.frame},
                      {"segment", f.segment},
                      {"add_m", value(f.add_m)},
                      {"iou", value(f.iou)}});
  return {{"name", run.name},
          {"category", run.category},
          {"diameter_m", run.diameter_m},
          {"diameter_source", run.diameter_from_bundle ? "object.diameter" : "mesh"},
          {"symmetries", run.symmetries},
          {"segments", segments},
          {"frames", frames}};
}

}  // namespace

std::string eval_table(std::span<const RunMetrics> runs,
                       const std::vector<MetricSummary>& summaries) {
  const std::vector<int> w = {26, 6, 7, 6, 6, 6, 6, 8, 6, 6, 7, 9, 9, 6};
  std::string out;
  for (const RunMetrics& run : runs) {
    char head[512];
    std::snprintf(head, sizeof head,
                  "%s (%s): diameter %.2f cm (%s); ADD over %zu symmetry transform%s\n",
                  run.name.c_str(), run.category.c_str(), 100 * run.diameter_m,
                  run.diameter_from_bundle ? "object.diameter" : "from the mesh", run.symmetries,
                  run.symmetries == 1 ? "" : "s");
    out += head;
    out += row({"segment", "frames", "ADD cm", "@1%", "@5%", "@10%", "rot deg", "trans cm", "IoU%",
                "SCA%", "SCA-ADD", "SCA-IoU.8", "SCA-IoU.6", "SCAgt%"},
               w);
    for (const SegmentMetrics& m : run.segments)
      out += row(
          {describe(m), std::to_string(m.frames), cell(m.add_m, 100, "%.2f"),
           cell(success(m, 0), 100, "%.0f"), cell(success(m, 1), 100, "%.0f"),
           cell(success(m, 2), 100, "%.0f"), cell(m.rotation_deg, 1, "%.2f"),
           cell(m.translation_cm, 1, "%.2f"), cell(m.iou, 100, "%.1f"), cell(m.sca, 100, "%.1f"),
           cell(m.sca_add, 100, "%.1f"), cell(m.sca_iou_80, 100, "%.1f"),
           cell(m.sca_iou_60, 100, "%.1f"), cell(m.sca_ground_truth, 100, "%.1f")},
          w);
    out += "\n";
  }
  out += row({"summary (segments)", "n", "ADD cm", "ADD@1", "ADD@5", "ADD@10", "rot deg",
              "trans cm", "IoU%", "SCA%", "SCA-ADD", "SCA-IoU.8", "SCA-IoU.6", "SCAgt%"},
             w);
  for (const MetricSummary& s : summaries)
    out +=
        row({s.group, std::to_string(s.segments), cell(s.add_m, 100, "%.2f"),
             cell(s.add_success[0], 100, "%.1f"), cell(s.add_success[1], 100, "%.1f"),
             cell(s.add_success[2], 100, "%.1f"), cell(s.rotation_deg, 1, "%.2f"),
             cell(s.translation_cm, 1, "%.2f"), cell(s.iou, 100, "%.1f"), cell(s.sca, 100, "%.1f"),
             cell(s.sca_add, 100, "%.1f"), cell(s.sca_iou_80, 100, "%.1f"),
             cell(s.sca_iou_60, 100, "%.1f"), cell(s.sca_ground_truth, 100, "%.1f")},
            w);
  return out;
}

nlohmann::json eval_json(std::span<const RunMetrics> runs,
                         const std::vector<MetricSummary>& summaries) {
  nlohmann::json runs_json = nlohmann::json::array();
  for (const RunMetrics& run : runs) runs_json.push_back(run_json(run));
  nlohmann::json groups = nlohmann::json::array();
  for (const MetricSummary& s : summaries)
    groups.push_back({{"group", s.group},
                      {"segments", s.segments},
                      {"with_pose", s.with_pose},
                      {"with_iou", s.with_iou},
                      {"with_sca", s.with_sca},
                      {"add_success",
                       {value(s.add_success[0]), value(s.add_success[1]), value(s.add_success[2])}},
                      {"add_m", value(s.add_m)},
                      {"rotation_deg", value(s.rotation_deg)},
                      {"translation_cm", value(s.translation_cm)},
                      {"iou", value(s.iou)},
                      {"sca", value(s.sca)},
                      {"sca_ground_truth", value(s.sca_ground_truth)},
                      {"sca_add", value(s.sca_add)},
                      {"sca_iou_0.8", value(s.sca_iou_80)},
                      {"sca_iou_0.6", value(s.sca_iou_60)}});
  return {{"copvk_eval", 1},
          {"add_thresholds", kAddThresholds},
          {"runs", runs_json},
          {"summaries", groups}};
}

}  // namespace copvk::eval
