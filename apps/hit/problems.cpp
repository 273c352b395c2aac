#include "hit/problems.h"

#include "copvk/engine/error.h"

namespace copvk::hit {

void Problems::add(const std::filesystem::path& file, const std::string& json_path,
                   const std::string& what) {
  list_.push_back(file.string() + ": " + (json_path.empty() ? "" : json_path + ": ") + what);
}

void Problems::throw_if_any(const std::string& title) const {
  if (list_.empty()) return;
  std::string message =
      title + ": " + std::to_string(list_.size()) + (list_.size() == 1 ? " problem" : " problems");
  for (const std::string& p : list_) message += "\n  " + p;
  fail_input(message);
}

}  // namespace copvk::hit
