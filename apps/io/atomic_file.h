#pragma once
// Atomic file replacement: data goes to a temporary file next to the target, which is renamed
// over the target only once it is complete, so readers never see a half-written file.
#include <filesystem>
#include <string>

namespace copvk::io {

// Writes `content` to `path` atomically. Throws copvk::Error naming the file on failure.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& content);

// A temporary file in the target's directory, named ".<stem>.tmp<pid>-<n><extension>" so that
// tools choosing a format by extension still see the real one. Removed on destruction unless
// commit() renamed it onto the target.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path target);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }

  // Renames the temporary file onto the target. Throws copvk::Error on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

}  // namespace copvk::io
