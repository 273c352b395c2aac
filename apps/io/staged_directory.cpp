#include "io/staged_directory.h"

#include <unistd.h>

#include <string>
#include <system_error>

#include "copvk/engine/error.h"

namespace copvk::io {

namespace fs = std::filesystem;

StagedDirectory::StagedDirectory(fs::path target) : target_(std::move(target)) {
  std::error_code ec;
  if (fs::exists(target_, ec) && !(fs::is_directory(target_) && fs::is_empty(target_)))
    fail_input(target_.string() + ": exists and is not an empty directory; choose a new -o");
  const fs::path parent = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  if (!fs::is_directory(parent, ec))
    fail_input(target_.string() + ": the parent directory " + parent.string() + " does not exist");
  std::string staged = ".";
  staged += target_.filename().string();
  staged += ".partial-";
  staged += std::to_string(getpid());
  staging_ = parent / staged;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_);
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::is_directory(target_, ec)) fs::remove(target_, ec);  // empty, checked above
  fs::rename(staging_, target_, ec);
  if (ec)
    fail_input(target_.string() + ": cannot move the finished bundle into place: " + ec.message());
  committed_ = true;
}

}  // namespace copvk::io
