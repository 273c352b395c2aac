#pragma once
// Stable-grasp priors in memory: per object category and hand side, object-in-hand poses
// T_hand_from_object clustered from ground truth (hit/grasp_priors_file.h reads and writes
// them as docs/format.md's "Stable-grasp priors").
#include <optional>
#include <string>
#include <vector>

#include "copvk/optim/solver/grasp_priors.h"

namespace copvk::cop {

struct GraspPriorSet {
  std::string category;
  std::string hand;               // "left" or "right"
  std::size_t samples = 0;        // poses clustered; the poses' members add up to it
  std::vector<GraspPrior> poses;  // largest cluster first
};

// The hand frame the priors' poses are in: the palm frame of copvk/optim/hands/palm_frame.h, which
// every hand model with contact regions shares, or the frame of the bundles' T_camera_from_hand
// (each hand model's own wrist convention; format 1.0's only frame).
enum class PriorFrame { Palm, Hand };

struct GraspPriors {
  PriorFrame frame = PriorFrame::Palm;
  std::string hand_frame;  // what the hand frame of T_hand_from_object is, in words
  std::vector<GraspPriorSet> sets;
  std::vector<std::string> warnings;  // members the reader does not know
};

// The poses for (category, hand), or nullopt where the priors have none.
std::optional<std::vector<GraspPrior>> find_grasp_priors(const GraspPriors& priors,
                                                         const std::string& category,
                                                         const std::string& hand);

}  // namespace copvk::cop
