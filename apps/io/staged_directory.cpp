#include "io/staged_directory.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

#include "copvk/engine/error.h"

namespace copvk::io {

namespace fs = std::filesystem;

namespace {

fs::path parent_of(const fs::path& target) {
  return target.parent_path().empty() ? fs::path(".") : target.parent_path();
}

// `target` without a trailing separator or "." and ".." steps ("out/" is the folder out, not
// something inside it), once its parent folders exist (as mkdir -p makes them).
fs::path with_parent(const fs::path& given) {
  fs::path target = given.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  if (target.empty() || target.filename() == "." || target.filename() == "..")
    fail_input(given.string() + ": expected an output folder's name (not . or ..)");
  std::error_code ec;
  const fs::path parent = parent_of(target);
  if (!fs::is_directory(parent, ec)) fs::create_directories(parent, ec);
  if (!fs::is_directory(parent, ec))
    fail_input(target.string() + ": cannot create the parent directory " + parent.string() +
               (ec ? ": " + ec.message() : ""));
  return target;
}

// Everything under `dir` and `dir` itself reach the disk before the rename that publishes it.
void sync_tree(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> paths;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec))
    paths.push_back(it->path());
  paths.push_back(dir);
  for (const fs::path& p : paths) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;  // a symlink; copvk writes none
    const int synced = ::fsync(fd);
    ::close(fd);
    if (synced != 0)
      fail_input(p.string() + ": cannot flush the output to disk: " + std::strerror(errno));
  }
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

StagedDirectory::StagedDirectory(fs::path target, std::string marker)
    : target_(with_parent(target)), lock_(target_) {
  std::error_code ec;
  const fs::path parent = parent_of(target_);
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec))
      fail_input(target_.string() + ": exists and is not a directory; choose a new -o");
    const bool empty = fs::directory_iterator(target_, ec) == fs::directory_iterator();
    if (!empty && (marker.empty() || !fs::exists(target_ / marker, ec)))
      fail_input(target_.string() + (marker.empty()
                                         ? ": exists and is not an empty directory; choose a new -o"
                                         : ": a folder that is not a copvk output (no " + marker +
                                               "); expected a new or empty folder, or an earlier "
                                               "output, which is replaced"));
  }
  // Under the lock, a staging folder of this target is a dead writer's: remove it.
  const std::string prefix = "." + target_.filename().string() + ".partial-";
  for (const auto& entry : fs::directory_iterator(parent, ec))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(entry.path(), ec);
  staging_ = parent / (prefix + std::to_string(getpid()));
  fs::create_directories(staging_, ec);
  if (ec) fail_input(staging_.string() + ": cannot create the staging directory: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  sync_tree(staging_);
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    fs::rename(staging_, target_, ec);
    if (ec)
      fail_input(target_.string() +
                 ": cannot move the finished output into place: " + ec.message());
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) ==
             0) {
    fs::remove_all(staging_, ec);  // now the earlier output
  } else {
    // No atomic exchange here (NFS, some FUSE): the earlier output steps aside first, and comes
    // back if the new one cannot take its place.
    const fs::path aside = parent_of(target_) /
                           ("." + target_.filename().string() + ".old-" + std::to_string(getpid()));
    fs::remove_all(aside, ec);
    fs::rename(target_, aside, ec);
    if (ec) fail_input(target_.string() + ": cannot replace the earlier output: " + ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code back;
      fs::rename(aside, target_, back);
      fail_input(target_.string() +
                 ": cannot move the finished output into place: " + ec.message());
    }
    fs::remove_all(aside, ec);
  }
  committed_ = true;
  sync_directory(parent_of(target_));
}

}  // namespace copvk::io
