#include "batch/bundle_list.h"

#include <algorithm>
#include <fstream>
#include <map>

#include "copvk/engine/error.h"

namespace copvk::batch {

namespace fs = std::filesystem;

std::vector<fs::path> read_bundle_list(const fs::path& list_file) {
  std::ifstream in(list_file);
  if (!in) fail_input(list_file.string() + ": cannot read the bundle list");
  std::vector<fs::path> folders;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const fs::path folder(line.substr(first));
    folders.push_back(folder.is_absolute() ? folder : list_file.parent_path() / folder);
  }
  if (in.bad()) fail_input(list_file.string() + ": reading the bundle list failed");
  return folders;
}

std::vector<BatchBundle> batch_bundles(const std::vector<fs::path>& folders) {
  if (folders.empty())
    fail_input("batch: no bundles given (expected BUNDLE_DIR... or --list FILE)");
  std::map<std::string, fs::path> by_name;
  for (const fs::path& folder : folders) {
    const std::string name = folder.lexically_normal().filename().empty()
                                 ? folder.lexically_normal().parent_path().filename().string()
                                 : folder.lexically_normal().filename().string();
    if (name.empty() || name == "." || name == "..")
      fail_input("batch: " + folder.string() + ": expected a bundle folder with a name");
    const auto [it, added] = by_name.emplace(name, folder);
    if (!added)
      fail_input("batch: " + it->second.string() + " and " + folder.string() + " are both named '" +
                 name + "' (their outputs would be the same OUT/" + name + "/)");
  }
  std::vector<BatchBundle> bundles;
  for (const auto& [name, folder] : by_name) bundles.push_back({name, folder});
  return bundles;
}

}  // namespace copvk::batch
