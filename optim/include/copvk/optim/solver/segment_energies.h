#pragma once
// Every energy of one timeline segment (docs/method.md, "Energies") for K initialisations x T
// frames in one call, with gradients per pose parameter: E_mask through the soft-silhouette
// renderer and E_SG, E_push, E_pull through the hand-object energies, both on the GPU, chained
// on the host to each (k, t) pose and the per-init scale.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "copvk/engine/context.h"
#include "copvk/engine/geometry_energies.h"
#include "copvk/engine/silhouette_renderer.h"
#include "copvk/optim/pose/pose_gradients.h"

namespace copvk {

// The object: its mesh in the object frame and angle-weighted vertex normals, xyz each.
struct ObjectMesh {
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
  std::vector<float> normals;
};

// What stays fixed while a segment is optimised. Poses map the object into one frame per
// segment: the hand frame for hand segments, the world frame for static ones.
struct SegmentFrames {
  std::uint32_t frames = 0;                                // T
  std::vector<std::array<float, 16>> T_camera_from_frame;  // T, row-major
  std::vector<Intrinsics> crop_intrinsics;                 // T, of each frame's R x R crop
  std::vector<std::uint8_t> labels;                        // T x R x R values of Label
  // Contact vertices in the same frame as the poses, for hand segments; its frame weights
  // lambda_f are taken from the crops' focal lengths (docs/method.md, "Energies"), so they need
  // not be set.
  std::optional<HandContacts> hand;
};

struct SegmentWeights {
  bool mask = true;
  GeometryTerms geometry;  // used only where the segment has a hand
};

struct SegmentEvaluation {
  // Per initialisation, summed over frames, weights included.
  std::vector<double> mask, stable_grasp, push, pull, total;
  std::vector<float> mask_per_view;  // K x T, E_mask of each image
  // K x T: d total / d T_frame_from_object of pose (k, t), and its share of d total / d s_k;
  // E_mask's alone where the geometric terms were given their own poses.
  std::vector<PoseGradient> grad;
  // K x T, where the geometric terms were given their own poses: their gradient at those.
  std::vector<PoseGradient> geometry_grad;
};

class SegmentEnergies {
 public:
  SegmentEnergies(const Context& context, ObjectMesh object, const RenderSettings& render = {});
  ~SegmentEnergies();
  SegmentEnergies(const SegmentEnergies&) = delete;
  SegmentEnergies& operator=(const SegmentEnergies&) = delete;

  // Checks and uploads the segment; the targets are packed once here for all evaluations.
  void set_segment(SegmentFrames frames);
  std::uint32_t frames() const;  // T of the segment set, 0 before
  // The soft silhouette's blur (px^2) of later evaluations.
  void set_sigma(float sigma_px);
  // `poses`: K x T T_frame_from_object, row-major, (k, t) at k T + t; `scales`: K. Where
  // `geometry_poses` (K x T) are given, the hand-object terms see the object there instead
  // (PoseLayout::CorrectedHand), the masks at `poses`.
  SegmentEvaluation evaluate(std::span<const std::array<float, 16>> poses,
                             std::span<const float> scales, const SegmentWeights& weights = {},
                             std::span<const std::array<float, 16>> geometry_poses = {});
  // K x T: the occlusion-aware IoU of each view (docs/method.md, "Metrics"; S > 0.5 against
  // its crop's labels).
  std::vector<double> ious(std::span<const std::array<float, 16>> poses,
                           std::span<const float> scales);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copvk
