#include "copvk/cop/grasp_prior_sets.h"

namespace copvk::cop {

std::optional<std::vector<GraspPrior>> find_grasp_priors(const GraspPriors& priors,
                                                         const std::string& category,
                                                         const std::string& hand) {
  for (const GraspPriorSet& s : priors.sets)
    if (s.category == category && s.hand == hand) return s.poses;
  return std::nullopt;
}

}  // namespace copvk::cop
