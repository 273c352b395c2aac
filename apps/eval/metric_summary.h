#pragma once
// Segment metrics averaged over groups of segments (a segment type, a category), as the
// paper's tables report them: each segment counts once, whatever its length.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "eval/run_metrics.h"

namespace copvk::eval {

struct MetricSummary {
  std::string group;
  std::size_t segments = 0;
  // Means over the segments where each is defined (e.g. ADD needs ground truth, SCA a hand
  // segment); `with_*` counts them. Success rates and SCA products as fractions in [0, 1].
  std::size_t with_pose = 0, with_iou = 0, with_sca = 0;
  std::array<std::optional<double>, 3> add_success;  // at kAddThresholds
  std::optional<double> add_m, rotation_deg, translation_cm, iou;
  std::optional<double> sca, sca_ground_truth, sca_add, sca_iou_80, sca_iou_60;
};

MetricSummary summarise(std::string group, std::span<const SegmentMetrics* const> segments);

// Over every segment of `runs`: "all", then per segment type present (static, unstable,
// stable); where the runs have more than one object category, per category ("mug") and per
// category and type ("mug stable"), categories in alphabetical order.
std::vector<MetricSummary> summarise_runs(std::span<const RunMetrics> runs);

}  // namespace copvk::eval
