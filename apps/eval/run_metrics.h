#pragma once
// `copvk eval`: the metrics of docs/method.md ("Metrics") of one run's poses per timeline segment.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "copvk/engine/context.h"
#include "hit/bundle.h"
#include "results/poses_file.h"

namespace copvk::eval {

// ADD success thresholds, fractions of the object's diameter.
constexpr std::array<double, 3> kAddThresholds = {0.01, 0.05, 0.10};

struct SegmentMetrics {
  std::size_t index = 0;
  hit::SegmentType type = hit::SegmentType::Static;
  std::optional<std::string> hand;
  std::int64_t first = 0, last = 0;
  std::size_t frames = 0;  // poses.json records of this segment

  // Against the 3D ground truth, over the frames that have a ground-truth pose (`pose_frames`).
  std::size_t pose_frames = 0;
  std::optional<double> add_m;                     // symmetry-aware ADD, mean over frames, metres
  std::optional<double> add_plain_m;               // the same without symmetries
  std::optional<std::array<bool, 3>> add_success;  // add_m < kAddThresholds x diameter
  std::optional<double> rotation_deg, translation_cm;  // means, of the best symmetry's pose

  std::optional<double> iou;  // mean over the frames with a non-empty object mask
  // Hand segments: SCA of the predicted object with the bundle's hand over the frames that
  // see the hand; and of the ground-truth object with the ground-truth hand, where known.
  std::optional<double> sca, sca_ground_truth;
  std::optional<double> sca_add;                 // sca x ADD@10% success
  std::optional<double> sca_iou_80, sca_iou_60;  // sca x [iou > 0.8], x [iou > 0.6]
};

// One frame of a segment (a poses.json record): its ADD where it has a ground-truth pose, its
// IoU where its object mask is not empty.
struct FrameMetrics {
  std::int64_t frame = 0;
  std::size_t segment = 0;
  std::optional<double> add_m, iou;
};

struct RunMetrics {
  std::string name, category;
  double diameter_m = 0;
  bool diameter_from_bundle = false;
  std::size_t symmetries = 1;  // transforms ADD minimises over, the identity included
  std::vector<SegmentMetrics> segments;
  std::vector<FrameMetrics> frames;  // in frame order, segment by segment
};

// `poses`: read_poses_json's records for `bundle`. Renders on `context` for the IoU.
RunMetrics evaluate_run(const Context& context, const hit::Bundle& bundle,
                        const std::vector<cop::FramePose>& poses);

}  // namespace copvk::eval
