#include "eval/metric_summary.h"

#include <map>

namespace copvk::eval {
namespace {

struct Mean {
  double sum = 0;
  std::size_t n = 0;
  void add(const std::optional<double>& v) {
    if (v) sum += *v, ++n;
  }
  std::optional<double> value() const {
    return n ? std::optional<double>(sum / double(n)) : std::nullopt;
  }
};

}  // namespace

MetricSummary summarise(std::string group, std::span<const SegmentMetrics* const> segments) {
  MetricSummary s;
  s.group = std::move(group);
  s.segments = segments.size();
  std::array<Mean, 3> success;
  Mean add, rotation, translation, iou, sca, sca_truth, sca_add, sca_iou_80, sca_iou_60;
  for (const SegmentMetrics* m : segments) {
    if (m->add_success)
      for (std::size_t k = 0; k < success.size(); ++k) success[k].add(double((*m->add_success)[k]));
    add.add(m->add_m);
    rotation.add(m->rotation_deg);
    translation.add(m->translation_cm);
    iou.add(m->iou);
    sca.add(m->sca);
    sca_truth.add(m->sca_ground_truth);
    sca_add.add(m->sca_add);
    sca_iou_80.add(m->sca_iou_80);
    sca_iou_60.add(m->sca_iou_60);
  }
  s.with_pose = add.n;
  s.with_iou = iou.n;
  s.with_sca = sca.n;
  for (std::size_t k = 0; k < success.size(); ++k) s.add_success[k] = success[k].value();
  s.add_m = add.value();
  s.rotation_deg = rotation.value();
  s.translation_cm = translation.value();
  s.iou = iou.value();
  s.sca = sca.value();
  s.sca_ground_truth = sca_truth.value();
  s.sca_add = sca_add.value();
  s.sca_iou_80 = sca_iou_80.value();
  s.sca_iou_60 = sca_iou_60.value();
  return s;
}

std::vector<MetricSummary> summarise_runs(std::span<const RunMetrics> runs) {
  constexpr hit::SegmentType kTypes[] = {hit::SegmentType::Static, hit::SegmentType::Unstable,
                                         hit::SegmentType::Stable};
  std::vector<const SegmentMetrics*> all;
  std::map<std::string, std::vector<const SegmentMetrics*>> by_category;
  for (const RunMetrics& run : runs)
    for (const SegmentMetrics& m : run.segments) {
      all.push_back(&m);
      by_category[run.category].push_back(&m);
    }
  const auto of_type = [](const std::vector<const SegmentMetrics*>& from, hit::SegmentType t) {
    std::vector<const SegmentMetrics*> out;
    for (const SegmentMetrics* m : from)
      if (m->type == t) out.push_back(m);
    return out;
  };
  std::vector<MetricSummary> out{summarise("all", all)};
  for (const hit::SegmentType t : kTypes)
    if (const auto segments = of_type(all, t); !segments.empty())
      out.push_back(summarise(hit::segment_type_name(t), segments));
  if (by_category.size() < 2) return out;
  for (const auto& [category, segments] : by_category) {
    out.push_back(summarise(category, segments));
    for (const hit::SegmentType t : kTypes)
      if (const auto typed = of_type(segments, t); !typed.empty())
        out.push_back(summarise(category + " " + hit::segment_type_name(t), typed));
  }
  return out;
}

}  // namespace copvk::eval
