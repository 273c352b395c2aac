#include "copvk/optim/solver/segment_solver.h"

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
  std::vector<float> trace{};
};

// The poses and scales of the given starts as SegmentEnergies takes them, and for
// PoseLayout::CorrectedHand the geometric terms' own poses (else empty).
struct Batch {
  std::vector<std::array<float, 16>> poses, geometry_poses;
  std::vector<float> scales;
};

Batch batch(const std::vector<Running>& runs, const std::vector<std::size_t>& which) {
  Batch b;
  for (std::size_t k : which) {
    const PoseParameters& p = runs[k].params;
    const auto m = p.matrices();
    b.poses.insert(b.poses.end(), m.begin(), m.end());
    if (p.layout() == PoseLayout::CorrectedHand) {
      const auto g = p.geometry_matrices();
      b.geometry_poses.insert(b.geometry_poses.end(), g.begin(), g.end());
    }
    b.scales.push_back(float(p.scale()));
  }
  return b;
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
    if (!s.per_frame.empty() && settings.layout == PoseLayout::Shared)
      fail_input("segment solver: start '" + s.source +
                 "' has a pose per frame, but the segment shares one pose");
    const PoseParameters p =
        s.per_frame.empty()
            ? PoseParameters(settings.layout, energies.frames(), s.T_frame_from_object, s.scale,
                             settings.optimise_scale)
            : PoseParameters(settings.layout, energies.frames(), s.per_frame, s.scale,
                             settings.optimise_scale);
    T = p.frames();
    runs.push_back({p, Adam(std::size_t(p.values().size()), settings.adam), p.values()});
  }

  if (coarse.energies && coarse.energies->frames() != energies.frames())
    fail_input("segment solver: the coarse stage has " + std::to_string(coarse.energies->frames()) +
               " frames, the segment " + std::to_string(energies.frames()));
  SegmentWeights coarse_weights = settings.weights;
  coarse_weights.geometry.stable_grasp_weight *= coarse.geometry_scale;
  coarse_weights.geometry.physical_weight *= coarse.geometry_scale;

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
      const Batch b = batch(runs, active);
      const std::vector<double> ious = E.ious(b.poses, b.scales);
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
    const Batch b = batch(runs, active);
    const double along = settings.iterations > 1 ? double(step) / (settings.iterations - 1) : 1;
    E.set_sigma(
        float(settings.sigma_start * std::pow(settings.sigma_end / settings.sigma_start, along)) *
        (is_coarse ? coarse.sigma_scale : 1.0f));
    const SegmentEvaluation e = E.evaluate(b.poses, b.scales, weights, b.geometry_poses);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < active.size(); ++a) {
      Running& r = runs[active[a]];
      std::vector<PoseGradient> grad(e.grad.begin() + a * T, e.grad.begin() + (a + 1) * T);
      const std::span<const PoseGradient> geometry_grad =
          e.geometry_grad.empty() ? std::span<const PoseGradient>()
                                  : std::span(e.geometry_grad).subspan(a * T, T);
      const double smooth = smoothness(settings, b.poses, b.scales, a, T, grad);
      Eigen::VectorXd g = r.params.gradient(grad, geometry_grad);
      const double total = e.total[a] + smooth + r.params.correction_prior(settings.correction, g);
      if (!std::isfinite(total)) {
        r.diverged = true;
        r.params.values() = r.last_valid;
        continue;
      }
      best = std::min(best, total);
      ++r.steps;
      r.trace.push_back(float(total));
      r.last_valid = r.params.values();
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
  const Batch b = batch(runs, all);
  energies.set_sigma(settings.sigma_end);
  const SegmentEvaluation e =
      energies.evaluate(b.poses, b.scales, settings.weights, b.geometry_poses);
  const std::vector<double> ious = energies.ious(b.poses, b.scales);
  std::vector<SolvedStart> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    SolvedStart s;
    s.source = starts[k].source;
    s.preference = starts[k].preference;
    const PoseParameters& p = runs[k].params;
    for (std::uint32_t t = 0; t < T; ++t) s.poses.push_back(p.pose(t));
    if (p.layout() == PoseLayout::CorrectedHand)
      for (std::uint32_t t = 0; t < T; ++t) s.hand_corrections.push_back(p.correction(t));
    s.scale = runs[k].params.scale();
    s.mask = e.mask[k];
    s.stable_grasp = e.stable_grasp[k];
    s.push = e.push[k];
    s.pull = e.pull[k];
    std::vector<PoseGradient> unused(T);
    s.smoothness = smoothness(settings, b.poses, b.scales, k, T, unused);
    Eigen::VectorXd unused_values = Eigen::VectorXd::Zero(p.values().size());
    s.hand_prior = p.correction_prior(settings.correction, unused_values);
    s.total = e.total[k] + s.smoothness + s.hand_prior;
    for (std::uint32_t t = 0; t < T; ++t) s.iou += ious[k * T + t] / T;
    s.diverged = runs[k].diverged;
    s.dropped = runs[k].dropped;
    s.steps = runs[k].steps;
    s.zeroed_gradients = runs[k].zeroed;
    s.energy_trace = std::move(runs[k].trace);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace copvk
