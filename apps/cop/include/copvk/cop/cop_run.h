#pragma once
// COP along a whole timeline (paper section 4, docs/method.md): each segment solved with its
// type's parameters, energies and initialisations, all initialisations in one batch, and the
// best pose propagated into the next segment in the authors' visiting order; and the baselines
// the paper compares with, on the same initialisations.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "copvk/cop/frame_poses.h"
#include "copvk/cop/grasp_prior_sets.h"
#include "copvk/cop/initialisations.h"
#include "copvk/cop/segment_input.h"
#include "copvk/cop/timeline.h"
#include "copvk/cop/unseen_hand_frames.h"
#include "copvk/engine/context.h"
#include "copvk/optim/solver/segment_solver.h"

namespace copvk::cop {

enum class Method {
  Cop,        // E_SG in stable grasps, propagation
  CopNoProp,  // the same without propagation
  Dynamic,    // per-frame poses without E_SG (lambda_1 = 0)
  Rigid,      // one T_hand_from_object per hand segment
  // HOMan (Hasson et al. 2021) as docs/design.md states it: per-frame poses in every segment,
  // E_mask, contact (E_pull) and collision (E_push), and the object's temporal smoothness in
  // the camera frame; no E_SG, no propagation.
  Homan,
};
// "cop", "cop-noprop", "dynamic", "rigid", "homan".
const char* method_name(Method method);
std::optional<Method> method_from_name(const std::string& name);
// Every method's name, for messages: "cop, cop-noprop, dynamic, rigid or homan".
std::string method_names();

enum class Select { Iou, Mask };  // the best initialisation: highest mean IoU, lowest E_mask
enum class Order { Circle, Forward };
enum class ScaleMode { Auto, Optimise, Fixed };
// How a static segment's pose starts the unstable segment next to it: the object at rest in
// the world in every frame, or moving with the hand from the transition frame (the released
// code: every frame starts from that frame's T_hand_from_object).
enum class IntoUnstable { AtRest, WithHand };
// Frames of hand segments where the object is seen but the hand is not: fitted to the mask
// alone from their neighbours (cop/unseen_hand_frames.h), or interpolated like the frames
// that were not sampled.
enum class UnseenHand { Fit, Interpolate };

struct CopSettings {
  Method method = Method::Cop;
  int iterations = 200;
  double learning_rate = 1e-2;
  std::size_t frames = 30;  // sampled per segment
  float lambda_sg = 1, lambda_phys = 1;
  // E_push and E_pull's weight in unstable segments (unset: lambda_phys, the paper's weight;
  // docs/method.md, "Energies"). E_pull draws all five fingertips onto the object, which an
  // unstable contact does not hold: at the truth of the generated timelines they are 1.7 cm off
  // the surface there on average, 0.4 cm in stable grasps (`copvk grasps`, docs/experiments.md).
  // 0 by default: on the independent generator's dev_hits unstable ADD@10 % is 100 % without
  // them, 66.7 % with E_pull limited to 1 cm (pull_reach_unstable), 0 % with the paper's.
  std::optional<float> lambda_phys_unstable = 0.0f;
  // In unstable segments a fingertip farther than this off the object (metres) is not pulled
  // onto it (GeometryTerms::pull_reach; 0: no limit, the paper's E_pull, docs/method.md,
  // "Energies").
  double pull_reach_unstable = 0;
  // The same in stable grasps, where fingers may be held off the object (0: the paper's
  // E_pull). 1 cm: on generated UmeTrack grasps with fingers held off, stable ADD@10 % 91.7 %
  // against 75 % with the paper's; with every finger on, copvk's hand 100 % either way,
  // dev_hits 100 % either way (docs/experiments.md).
  double pull_reach_stable = 0.01;
  Select select = Select::Iou;
  Order order = Order::Circle;
  IntoUnstable into_unstable = IntoUnstable::AtRest;
  UnseenHand unseen_hand = UnseenHand::Fit;
  // A stable grasp with an unstable segment and then a solved static one on a side also starts
  // from the static pose followed to it by the masks alone (cop/tracked_start.h; COP only).
  bool tracked_start = true;
  int mask_fit_iterations = 50;  // per frame, for both
  bool unstable_sg = false;      // E_SG in unstable segments too (the released code's behaviour)
  // Stable grasps: the object rigid in the hand, the hand's estimated pose corrected per frame
  // within hand_prior (PoseLayout::CorrectedHand; COP and its variants with E_SG). Off: the
  // paper's pose per frame held together by E_SG alone (docs/method.md, "Poses, optimiser and
  // starts").
  bool correct_hand = true;
  HandCorrectionPrior hand_prior;
  // Static segments start from the mesh's likely resting faces (or object.up), each at
  // static_yaws turns about the world's up; Paper is the paper's z-up mesh at the same yaws
  // (cop/initialisations.h; docs/method.md, "Poses, optimiser and starts").
  StaticStarts static_starts = StaticStarts::Resting;
  std::size_t static_yaws = 10;
  int render_size = 256;
  // The soft silhouette's blur in px^2 at R = 256, scaled by (R / 256)^2 so that it is the
  // same fraction of the crop at any R: from 1.64, the blur of docs/method.md ("Soft
  // silhouette"), at the first step down to sigma_end at the last (SegmentSolver's
  // coarse-to-fine schedule).
  float sigma_start_256 = 1.64f, sigma_end_256 = 0.1f;
  // Auto: held at 1 where the timeline's object is the instance itself
  // (ObjectTemplate::is_instance), optimised otherwise.
  ScaleMode scale = ScaleMode::Auto;
  const GraspPriors* priors = nullptr;
  // Stable grasps of a category without priors start from this many rotations spread over
  // SO(3) about the palm (the paper: 10; docs/method.md, "Poses, optimiser and starts"). On the
  // HOT3D sample's mouse 10 and 32 end 6.3 cm off, 64 at 0.27 cm (docs/experiments.md).
  std::size_t spread_starts = 64;
  // After this fraction of the steps only the `keep` starts with the highest mean IoU go on
  // (keep 0: all of them run every step).
  double prune_fraction = 0.2;
  std::size_t keep = 3;
  // Coarse to fine: the first coarse_fraction of each visit's steps render at
  // coarse_render_size (-1: render_size / 2; 0: every step at render_size). On 30-frame stable
  // grasps at R = 256 it took 86-101 s down to 55-66 s at the same ADD (docs/experiments.md).
  int coarse_render_size = -1;
  double coarse_fraction = 0.75;
  // The coarse stage draws and weighs a simplified mesh: coarse_mesh_fraction of the faces
  // (1: the full mesh), fewer where that would move the surface by more than coarse_mesh_error
  // of the mesh's extent. A silhouette's cost grows with the faces drawn, E_SG's with the
  // vertices; the fine steps use the full mesh.
  double coarse_mesh_fraction = 0.25;
  double coarse_mesh_error = 0.02;
  // HOMan's weight on the mean squared vertex displacement (m^2) between consecutive frames.
  double lambda_smooth = 2000;
};

// The coarse steps' render size: coarse_render_size, or half the render size where it is -1
// (0: no coarse steps).
int coarse_render_size(const CopSettings& settings);

struct SolvedSegment {
  SegmentInput input;
  std::vector<SolvedStart> starts;  // every visit's, in the order they ran
  std::size_t chosen = 0;           // into starts
  std::string reason;
  std::size_t visits = 0;
  double seconds = 0;
};

struct CopProgress {
  std::size_t visit = 0, visits = 0, segment = 0;
  int step = 0, steps = 0;
  std::size_t starts = 0;
  double best_total = 0;
};

struct CopResult {
  std::vector<SolvedSegment> segments;
  std::vector<std::size_t> visits;  // segment indices in the order solved
  bool scale_optimised = true;
  int iterations = 0;                                 // per visit
  std::size_t coarse_faces = 0, coarse_vertices = 0;  // the coarse stage's mesh (0: none)
  double coarse_mesh_error = 0;                       // its deviation, relative to the extent
  std::vector<TrackedFrame> unseen_hand;              // the unseen-hand frames fitted
  double unseen_hand_seconds = 0;
  std::vector<RestingOrientation> resting;  // what static segments started from (if any)
};

// The segments in the order they are solved: Circle starts at the longest static segment (the
// first segment where there is none), sweeps back to the first, forward to the last and back
// to the start ([S, U, G] -> 0 1 2 1 0); Forward is 0 .. N-1. Methods without propagation
// visit each segment once, in order.
std::vector<std::size_t> visiting_order(const Timeline& timeline, Method method, Order order);

// The chosen initialisation's pose at every sampled frame and the fitted unseen-hand frames,
// in the camera frame (complete_poses gives every frame's from them).
std::vector<PoseSample> pose_samples(const CopResult& result);

// The best of a segment's starts by `select` among those that ran to the end without
// diverging, else among the dropped ones, and why ("highest mean IoU (0.912)"); by IoU, of
// those within 0.01 of the highest, the one whose start is preferred (SegmentStart::preference). A
// dropped start's pose is half-optimised; at full size its IoU can still beat the finished starts',
// as a cup's prior dropped at step 40 did, turned 73 degrees. Throws copvk::Error (Numerical) when
// every start diverged.
std::size_t choose_start(const SolvedSegment& segment, Select select, std::string& reason);

// Throws copvk::Error (InvalidInput) for a timeline that check_timeline refuses or a segment
// without usable frames, (Numerical) when every initialisation of a segment diverges. `on_step`
// is called after each optimiser step, on the calling thread; to cancel, throw from it: the
// exception passes through run_cop, which leaves nothing behind.
CopResult run_cop(const Context& context, const Timeline& timeline, const CopSettings& settings,
                  const std::function<void(const CopProgress&)>& on_step = {});

}  // namespace copvk::cop
