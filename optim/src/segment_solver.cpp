#include "copvk/optim/segment_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "copvk/engine/error.h"

namespace copvk {
namespace {

constexpr std::size_t kPruneShare = 4;  // each pruning keeps a quarter of the starts

struct Running {
  PoseParameters params;
  Adam adam;
  Eigen::VectorXd last_valid;
  bool diverged = false, dropped = false;
  int steps = 0;
  std::size_t zeroed = 0;
};

// The poses and scales of the given starts, as SegmentEnergies takes them.
void batch(const std::vector<Running>& runs, const std::vector<std::size_t>& which,
           std::vector<std::array<float, 16>>& poses, std::vector<float>& scales) {
  poses.clear();
  scales.clear();
  for (std::size_t k : which) {
    const auto m = runs[k].params.matrices();
    poses.insert(poses.end(), m.begin(), m.end());
    scales.push_back(float(runs[k].params.scale()));
  }
}

// The smoothness term of batch entry `a` (0 without one), its gradient added into `grad`.
double smoothness(const SolverSettings& settings, std::span<const std::array<float, 16>> poses,
                  std::span<const float> scales, std::size_t a, std::uint32_t T,
                  std::span<PoseGradient> grad) {
  if (!settings.smoothness) return 0;
  return add_temporal_smoothness(*settings.smoothness, poses.subspan(a * T, T), scales[a], grad);
}

}  // namespace

std::vector<SolvedStart> solve_segment(SegmentEnergies& energies,
                                       std::span<const SegmentStart> starts,
                                       const SolverSettings& settings,
                                       const std::function<void(int, double)>& on_step,
                                       const CoarseStage& coarse) {
  if (starts.empty()) fail_input("segment solver: no initialisations");
  if (settings.iterations < 0) fail_input("segment solver: negative iteration count");
  std::vector<Running> runs;
  std::uint32_t T = 0;
  for (const SegmentStart& s : starts) {
    if (!s.per_frame.empty() && settings.layout != PoseLayout::PerFrame)
      fail_input("segment solver: start '" + s.source +
                 "' has a pose per frame, but the segment shares one pose");
    const PoseParameters p =
        s.per_frame.empty()
            ? PoseParameters(settings.layout, energies.frames(), s.T_frame_from_object, s.scale,
                             settings.optimise_scale)
            : PoseParameters(energies.frames(), s.per_frame, s.scale, settings.optimise_scale);
    T = p.frames();
    runs.push_back({p, Adam(std::size_t(p.values().size()), settings.adam), p.values()});
  }

  if (coarse.energies && coarse.energies->frames() != energies.frames())
    fail_input("segment solver: the coarse stage has " + std::to_string(coarse.energies->frames()) +
               " frames, the segment " + std::to_string(energies.frames()));
  SegmentWeights coarse_weights = settings.weights;
  coarse_weights.geometry.stable_grasp_weight *= coarse.geometry_scale;
  coarse_weights.geometry.physical_weight *= coarse.geometry_scale;

  std::vector<std::array<float, 16>> poses;
  std::vector<float> scales;
  for (int step = 0; step < settings.iterations; ++step) {
    const bool is_coarse = coarse.energies && step < coarse.steps;
    SegmentEnergies& E = is_coarse ? *coarse.energies : energies;
    const SegmentWeights& weights = is_coarse ? coarse_weights : settings.weights;
    std::vector<std::size_t> active;
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (!runs[k].diverged && !runs[k].dropped) active.push_back(k);
    if (active.empty()) break;
    const bool prune =
        settings.keep > 0 && active.size() > settings.keep &&
        (settings.prune_after == 0 ? step == 0 : step > 0 && step % settings.prune_after == 0);
    if (prune) {
      const std::size_t survivors =
          settings.prune_after == 0
              ? settings.keep
              : std::max(settings.keep, (active.size() + kPruneShare - 1) / kPruneShare);
      batch(runs, active, poses, scales);
      const std::vector<double> ious = E.ious(poses, scales);
      std::vector<std::pair<double, std::size_t>> ranked;
      for (std::size_t a = 0; a < active.size(); ++a) {
        double iou = 0;
        for (std::uint32_t t = 0; t < T; ++t) iou += ious[a * T + t];
        ranked.emplace_back(-iou, active[a]);
      }
      std::sort(ranked.begin(), ranked.end());
      active.clear();
      for (std::size_t r = 0; r < ranked.size(); ++r) {
        if (r < survivors)
          active.push_back(ranked[r].second);
        else
          runs[ranked[r].second].dropped = true;
      }
      std::sort(active.begin(), active.end());
    }
    batch(runs, active, poses, scales);
    const double along = settings.iterations > 1 ? double(step) / (settings.iterations - 1) : 1;
    E.set_sigma(
        float(settings.sigma_start * std::pow(settings.sigma_end / settings.sigma_start, along)) *
        (is_coarse ? coarse.sigma_scale : 1.0f));
    const SegmentEvaluation e = E.evaluate(poses, scales, weights);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < active.size(); ++a) {
      Running& r = runs[active[a]];
      std::vector<PoseGradient> grad(e.grad.begin() + a * T, e.grad.begin() + (a + 1) * T);
      const double total = e.total[a] + smoothness(settings, poses, scales, a, T, grad);
      if (!std::isfinite(total)) {
        r.diverged = true;
        r.params.values() = r.last_valid;
        continue;
      }
      best = std::min(best, total);
      ++r.steps;
      r.last_valid = r.params.values();
      const Eigen::VectorXd g = r.params.gradient(grad);
      r.zeroed += r.adam.step(r.params.values(), g);
      if (!r.params.valid()) {
        r.diverged = true;
        r.params.values() = r.last_valid;
      }
    }
    if (on_step) on_step(step + 1, best);
  }

  std::vector<std::size_t> all(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) all[k] = k;
  batch(runs, all, poses, scales);
  energies.set_sigma(settings.sigma_end);
  const SegmentEvaluation e = energies.evaluate(poses, scales, settings.weights);
  const std::vector<double> ious = energies.ious(poses, scales);
  std::vector<SolvedStart> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    SolvedStart s;
    s.source = starts[k].source;
    s.preference = starts[k].preference;
    for (std::uint32_t t = 0; t < T; ++t) s.poses.push_back(runs[k].params.pose(t));
    s.scale = runs[k].params.scale();
    s.mask = e.mask[k];
    s.stable_grasp = e.stable_grasp[k];
    s.push = e.push[k];
    s.pull = e.pull[k];
    std::vector<PoseGradient> unused(T);
    s.smoothness = smoothness(settings, poses, scales, k, T, unused);
    s.total = e.total[k] + s.smoothness;
    for (std::uint32_t t = 0; t < T; ++t) s.iou += ious[k * T + t] / T;
    s.diverged = runs[k].diverged;
    s.dropped = runs[k].dropped;
    s.steps = runs[k].steps;
    s.zeroed_gradients = runs[k].zeroed;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace copvk
