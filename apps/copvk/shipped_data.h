#pragma once
// Files the copvk tool ships (the stable-grasp priors, the sample mesh), found beside the
// executable rather than at a path baked in at build time: <bin>/../share/copvk/ once installed,
// and the same layout in the build tree (build/apps/share/copvk/, laid out by CMake).
#include <filesystem>
#include <string>

namespace copvk::cli {

// The shipped file `relative` (e.g. "priors/epic_synth_priors.json"); it may not exist.
std::filesystem::path shipped_file(const std::string& relative);

}  // namespace copvk::cli
