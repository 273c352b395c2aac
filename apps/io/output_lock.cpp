#include "io/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "copvk/engine/error.h"

namespace copvk::io {

namespace fs = std::filesystem;

namespace {

std::string owner_of(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string owner(text, n > 0 ? std::size_t(n) : 0);
  while (!owner.empty() && (owner.back() == '\n' || owner.back() == '\0')) owner.pop_back();
  return owner.empty() ? "another process" : owner;
}

bool same_file(int fd, const fs::path& file) {
  struct stat open_one {
  }, named{};
  return ::fstat(fd, &open_one) == 0 && ::stat(file.c_str(), &named) == 0 &&
         open_one.st_dev == named.st_dev && open_one.st_ino == named.st_ino;
}

}  // namespace

OutputLock::OutputLock(const fs::path& output) {
  const fs::path parent = output.parent_path().empty() ? fs::path(".") : output.parent_path();
  file_ = parent / ("." + output.filename().string() + ".lock");
  // A lock file unlinked by its previous owner between our open and flock is not the lock any
  // more: try again on the file the name now holds.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0)
      fail_input(file_.string() +
                 ": cannot create the output's lock file: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string owner = owner_of(fd_);
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK)
        fail_input(output.string() + ": " + owner + " is writing this output (lock " +
                   file_.string() + "); wait for it to finish or choose another -o");
      fail_input(file_.string() + ": cannot lock the output: " + std::strerror(error));
    }
    if (same_file(fd_, file_)) break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) fail_input(file_.string() + ": cannot lock the output (the lock file keeps moving)");
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string owner =
      "copvk (pid " + std::to_string(::getpid()) + " on " + std::string(host) + ")\n";
  // The lock holds without this note; only another writer's message would be the poorer.
  [[maybe_unused]] const bool noted =
      ::ftruncate(fd_, 0) == 0 &&
      ::pwrite(fd_, owner.data(), owner.size(), 0) == static_cast<ssize_t>(owner.size());
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // Unlinked while still held, so that a writer who opens the name afterwards gets a new file.
  ::unlink(file_.c_str());
  ::close(fd_);
}

}  // namespace copvk::io
