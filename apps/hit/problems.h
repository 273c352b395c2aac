#pragma once
// Collects every problem a validation finds, so that all of them are reported at once.
#include <filesystem>
#include <string>
#include <vector>

namespace copvk::hit {

class Problems {
 public:
  // "<file>: <json path>: <what>"; an empty JSON path is left out.
  void add(const std::filesystem::path& file, const std::string& json_path,
           const std::string& what);
  // A message that names its file already (a loader's error).
  void add(std::string message) { list_.push_back(std::move(message)); }
  bool empty() const { return list_.empty(); }
  std::size_t size() const { return list_.size(); }
  // Throws copvk::Error (InvalidInput) listing them all, headed by `title`, when any exist.
  void throw_if_any(const std::string& title) const;

 private:
  std::vector<std::string> list_;
};

}  // namespace copvk::hit
