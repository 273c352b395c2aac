#pragma once
// A batch's finished outputs (copvk batch -o DIR): each DIR/<name>/ whose DONE names the bundle
// it was made from, sorted by name. The failed and unfinished ones are named in a warning.
#include <filesystem>
#include <utility>
#include <vector>

namespace copvk::cli {

// (output, bundle) pairs. Throws copvk::Error (InvalidInput) where DIR is not a directory or
// holds no finished output.
std::vector<std::pair<std::filesystem::path, std::filesystem::path>> batch_outputs(
    const std::filesystem::path& dir);

}  // namespace copvk::cli
