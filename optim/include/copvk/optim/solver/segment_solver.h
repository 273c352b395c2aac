#pragma once
// One segment's optimisation (docs/method.md, "Poses, optimiser and starts"): every
// initialisation's parameters updated by Adam from one batched evaluation of all energies per
// step.
#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "copvk/optim/pose/pose_parameters.h"
#include "copvk/optim/solver/adam.h"
#include "copvk/optim/solver/segment_energies.h"
#include "copvk/optim/solver/temporal_smoothness.h"

namespace copvk {

// One initialisation: the pose every frame starts from (T_frame_from_object, the frame being
// the segment's: world for static segments, hand for hand segments) and the object scale.
struct SegmentStart {
  Eigen::Isometry3d T_frame_from_object = Eigen::Isometry3d::Identity();
  double scale = 1;
  std::string source;  // "yaw 3", "prior 2", "propagated from segment 1", ...
  // Between results that fit the masks about equally well, the higher is chosen (a static
  // start on a steadier resting face over one on a less steady face).
  int preference = 0;
  // Where not empty, frame t's own start instead (one per frame; per-frame layouts only).
  std::vector<Eigen::Isometry3d> per_frame;
};

struct SolverSettings {
  PoseLayout layout = PoseLayout::PerFrame;
  bool optimise_scale = true;
  int iterations = 200;
  AdamSettings adam;
  SegmentWeights weights;
  // Coarse to fine: the soft silhouette's blur (px^2) falls geometrically from sigma_start at
  // the first step to sigma_end at the last. A wide blur reaches far but biases the fit: where
  // front and back faces meet at the contour, their halos add up outside the object but not
  // inside, so a wide blur shrinks the fitted silhouette (the object sits too far away).
  float sigma_start = 1.64f, sigma_end = 1.64f;
  // Dropping clear losers: every `prune_after` steps the starts with the highest mean IoU go
  // on, a quarter of them (rounded up) but never fewer than `keep`, until `keep` are left; with
  // prune_after 0, `keep` from the first step (keep 0: all go on to the end). Many starts
  // (a spread over SO(3)) are thinned in stages, so that one in a narrow basin is judged after
  // it has had time to converge; 12 or fewer are cut to 3 at once.
  int prune_after = 0;
  std::size_t keep = 0;
  // HOMan's temporal term, added to the energies where set (the HOMan baseline).
  std::optional<TemporalSmoothness> smoothness;
  // The prior on the hand's corrections (PoseLayout::CorrectedHand).
  HandCorrectionPrior correction;
};

struct SolvedStart {
  std::string source;
  int preference = 0;                    // the start's
  std::vector<Eigen::Isometry3d> poses;  // T, T_frame_from_object
  // PoseLayout::CorrectedHand: frame t's correction of the hand's pose, in the hand frame (T;
  // empty for the other layouts).
  std::vector<Eigen::Isometry3d> hand_corrections;
  double scale = 1;
  // At the returned poses, weights included, summed over the T frames.
  double mask = 0, stable_grasp = 0, push = 0, pull = 0, smoothness = 0, hand_prior = 0, total = 0;
  double iou = 0;  // mean over the T frames
  // The parameters stopped being usable (non-finite, a rotation that cannot be rebuilt, a
  // non-positive scale); the poses are the last usable ones.
  bool diverged = false;
  // Stopped by pruning (SolverSettings::keep): the poses are those of the step it stopped at.
  bool dropped = false;
  int steps = 0;  // steps taken: fewer than the iterations when it diverged or was dropped
  // The total energy at each step taken, before that step's update (the coarse steps' at
  // their render size, so the curve may jump where the fine steps begin).
  std::vector<float> energy_trace;
  std::size_t zeroed_gradients = 0;  // non-finite gradient entries taken as 0
};

// Coarse to fine in render size: the first `steps` steps evaluate on `energies`, the same
// segment set at a lower render size R_c. The crop's focal length, and so the frame weight
// lambda_f on the geometric terms (docs/method.md, "Energies"), shrinks with R_c;
// `geometry_scale` = R / R_c gives them their full-size weight back, and `sigma_scale` =
// (R_c / R)^2 keeps the blur the same fraction of the crop.
struct CoarseStage {
  SegmentEnergies* energies = nullptr;
  int steps = 0;
  float geometry_scale = 1, sigma_scale = 1;
};

// Optimises every start together: each step evaluates all energies of the starts still
// running in one call and updates each by its own Adam. `energies` must have its segment set.
// `on_step(step, best_total)` is called after each step (progress, interruption).
std::vector<SolvedStart> solve_segment(SegmentEnergies& energies,
                                       std::span<const SegmentStart> starts,
                                       const SolverSettings& settings,
                                       const std::function<void(int, double)>& on_step = {},
                                       const CoarseStage& coarse = {});

}  // namespace copvk
