#pragma once
// An output directory written whole: everything goes into ".<name>.partial-<pid>" beside the
// target, which replaces the target only when complete. An interrupted or failed write leaves
// the target as it was (an earlier complete output stays complete); a finished one holds no
// file of an earlier one. A lock (io/output_lock.h) keeps two writers off one target.
#include <filesystem>
#include <string>

#include "io/output_lock.h"

namespace copvk::io {

class StagedDirectory {
 public:
  // `target` may be missing or an empty directory; with a `marker` file name, also a directory
  // holding that file (an earlier output of the same kind), which commit() replaces. Missing
  // parent folders are made. Throws copvk::Error (InvalidInput) for anything else, when the
  // parent cannot be made, or when another process is writing the target.
  explicit StagedDirectory(std::filesystem::path target, std::string marker = {});
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  // Flushes the staged directory to disk and puts it in the target's place, in one atomic
  // exchange where the file system has one. Throws copvk::Error on failure, leaving the target
  // as it was.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  OutputLock lock_;
  bool committed_ = false;
};

}  // namespace copvk::io
