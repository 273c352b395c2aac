#pragma once
// An output directory written under a temporary name next to it (".<name>.partial-<pid>") and
// renamed into place when complete, so an interrupted or failed run leaves nothing that looks
// finished.
#include <filesystem>

namespace copvk::io {

class StagedDirectory {
 public:
  // Throws copvk::Error (InvalidInput) when `target` exists and is not an empty directory, or
  // its parent does not exist.
  explicit StagedDirectory(std::filesystem::path target);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  // Renames the staged directory onto the target. Throws copvk::Error on failure.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

}  // namespace copvk::io
