#pragma once
// One writer per output: an exclusive flock(2) on ".<name>.lock" beside the output, held for
// the lock's lifetime. The kernel drops it when its owner dies, so a killed run never leaves a
// stale lock; the file holds the owner's host and pid for the message another writer gets.
#include <filesystem>

namespace copvk::io {

class OutputLock {
 public:
  // Throws copvk::Error (InvalidInput) naming the output and the lock's owner when another
  // process holds it.
  explicit OutputLock(const std::filesystem::path& output);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace copvk::io
