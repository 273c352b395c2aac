#pragma once
// The bundles of a batch: named by their folders, sorted by name, so that every task of a
// batch sees the same list in the same order whatever order it was given in.
#include <filesystem>
#include <string>
#include <vector>

namespace copvk::batch {

struct BatchBundle {
  std::string name;              // the folder's name: the output goes to OUT/<name>/
  std::filesystem::path folder;  // as given, or relative to the list file's folder
};

// A list file: one bundle folder per line; blank lines and lines starting with '#' are
// skipped; a relative path is taken relative to the list file's folder. Throws copvk::Error
// (InvalidInput) naming the file where it cannot be read.
std::vector<std::filesystem::path> read_bundle_list(const std::filesystem::path& list_file);

// The folders, named and sorted by name. Throws copvk::Error (InvalidInput) for no folder, a
// folder without a name, and two folders of the same name (their outputs would collide).
std::vector<BatchBundle> batch_bundles(const std::vector<std::filesystem::path>& folders);

}  // namespace copvk::batch
