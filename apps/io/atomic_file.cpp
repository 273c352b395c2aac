#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "io/errors.h"

namespace copvk::io {

namespace fs = std::filesystem;

TemporaryFile::TemporaryFile(fs::path target) : target_(std::move(target)) {
  // The counter keeps names distinct when several threads of one process write the same target.
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on the chained operator+.
  std::string name = ".";
  name += target_.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += "-";
  name += std::to_string(counter++);
  name += target_.extension().string();
  temporary_ = target_.parent_path() / name;
}

TemporaryFile::~TemporaryFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

void TemporaryFile::commit() {
  // On the disk before the name: a crash after the rename never leaves a target whose data
  // had not reached the disk, and a delayed write error (ENOSPC, EIO) fails here, not later.
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    fail_file(target_, "cannot reopen the temporary file: " + std::string(std::strerror(errno)));
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (synced != 0)
    fail_file(target_, "cannot write the file to disk: " + std::string(std::strerror(error)));
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) fail_file(target_, "cannot move the finished temporary file into place: " + ec.message());
  committed_ = true;
}

void write_text_file_atomic(const fs::path& path, const std::string& content) {
  TemporaryFile temporary(path);
  {
    std::ofstream out(temporary.path(), std::ios::binary | std::ios::trunc);
    if (!out) {
      fail_file(path, "cannot create temporary file " + temporary.path().string() + ": " +
                          std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) fail_file(path, "write failed (disk full?)");
  }
  temporary.commit();
}

}  // namespace copvk::io
