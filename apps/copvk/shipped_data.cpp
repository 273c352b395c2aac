#include "shipped_data.h"

#include <system_error>

namespace copvk::cli {

std::filesystem::path shipped_file(const std::string& relative) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path bin = error ? std::filesystem::path(".") : exe.parent_path();
  return (bin / ".." / "share" / "copvk" / relative).lexically_normal();
}

}  // namespace copvk::cli
