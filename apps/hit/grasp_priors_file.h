#pragma once
// The stable-grasp priors file (docs/format.md, "Stable-grasp priors"): per object category and
// hand side, object-in-hand poses T_hand_from_object clustered from ground truth.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "copvk/cop/grasp_prior_sets.h"

namespace copvk::hit {

nlohmann::json grasp_priors_json(const cop::GraspPriors& priors);

// Writes the file atomically. Throws copvk::Error naming the file on failure.
void write_grasp_priors(const std::filesystem::path& file, const cop::GraspPriors& priors);

// Reads and checks the file. Throws copvk::Error (InvalidInput) listing every problem, each
// naming the file, the JSON path and what was expected.
cop::GraspPriors read_grasp_priors(const std::filesystem::path& file);

}  // namespace copvk::hit
