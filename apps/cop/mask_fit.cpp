#include "copvk/cop/mask_fit.h"

#include <map>

#include "cop/frame_crop.h"
#include "copvk/cop/segment_input.h"
#include "copvk/optim/geometry/row_major.h"

namespace copvk::cop {
namespace {

std::vector<std::array<float, 16>> matrices(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<std::array<float, 16>> out;
  for (const auto& T : poses) out.push_back(row_major(T));
  return out;
}

// The starts of one scale (indices into `starts`) that have a mask, fitted into `out`.
void fit_one_scale(SegmentEnergies& energies, const Timeline& b,
                   std::span<const FramePoseGuess> starts, const std::vector<std::size_t>& which,
                   int render_size, const MaskFitSettings& settings, std::vector<MaskFit>& out) {
  SegmentFrames frames;
  SegmentStart start;
  std::vector<std::size_t> fitted;
  for (std::size_t k : which) {
    auto crop = frame_crop(b, starts[k].frame_index, render_size);
    if (!crop) continue;
    fitted.push_back(k);
    frames.T_camera_from_frame.push_back(row_major(Eigen::Isometry3d::Identity()));
    frames.crop_intrinsics.push_back(crop->intrinsics);
    frames.labels.insert(frames.labels.end(), crop->labels.begin(), crop->labels.end());
    start.per_frame.push_back(starts[k].T_camera_from_object);
  }
  if (fitted.empty()) return;
  frames.frames = std::uint32_t(fitted.size());
  energies.set_segment(std::move(frames));
  start.scale = starts[which.front()].scale;
  start.source = "mask fit";

  SolverSettings s;
  s.iterations = settings.iterations;
  s.adam = settings.adam;
  s.optimise_scale = false;
  s.sigma_start = settings.sigma_start;
  s.sigma_end = settings.sigma_end;
  s.weights.geometry.stable_grasp = s.weights.geometry.push = s.weights.geometry.pull = false;
  const float scale = float(start.scale);
  energies.set_sigma(settings.sigma_end);
  const std::vector<double> start_ious = energies.ious(matrices(start.per_frame), {&scale, 1});
  const SolvedStart solved = solve_segment(energies, {&start, 1}, s).front();
  const std::vector<double> ious = energies.ious(matrices(solved.poses), {&scale, 1});
  for (std::size_t t = 0; t < fitted.size(); ++t) {
    MaskFit& f = out[fitted[t]];
    f.has_mask = true;
    f.start_iou = start_ious[t];
    if (!solved.diverged && ious[t] > start_ious[t]) {
      f.iou = ious[t];
      f.pose.T_camera_from_object = solved.poses[t];
    } else {
      f.iou = start_ious[t];
    }
  }
}

}  // namespace

FramePoseGuess carried(const Timeline& b, const FramePoseGuess& from, std::size_t i) {
  FramePoseGuess a = from;
  a.frame_index = i;
  a.T_camera_from_object = at_rest_in_frame(b, from.T_camera_from_object, from.frame_index, i);
  return a;
}

std::vector<MaskFit> fit_to_masks(SegmentEnergies& energies, const Timeline& b,
                                  std::span<const FramePoseGuess> starts, int render_size,
                                  const MaskFitSettings& settings) {
  std::vector<MaskFit> out(starts.size());
  std::map<double, std::vector<std::size_t>> by_scale;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    out[k].pose = starts[k];
    by_scale[starts[k].scale].push_back(k);
  }
  for (const auto& [scale, which] : by_scale)
    fit_one_scale(energies, b, starts, which, render_size, settings, out);
  return out;
}

std::vector<MaskFit> follow_masks(SegmentEnergies& energies, const Timeline& b,
                                  const FramePoseGuess& from, std::span<const std::size_t> frames,
                                  int render_size, const MaskFitSettings& settings) {
  std::vector<MaskFit> out;
  FramePoseGuess at = from;
  for (std::size_t i : frames) {
    const FramePoseGuess start = carried(b, at, i);
    out.push_back(fit_to_masks(energies, b, {&start, 1}, render_size, settings).front());
    at = out.back().pose;
  }
  return out;
}

}  // namespace copvk::cop
