#include "fuzz_input.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "copvk/engine/error.h"

namespace copvk::fuzz {

namespace fs = std::filesystem;

const fs::path& work_folder() {
  static const fs::path folder = [] {
    std::error_code ec;
    const fs::path base =
        fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path dir = base / ("copvk-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(work_folder(), ignored);
    });
    return dir;
  }();
  return folder;
}

fs::path write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  const fs::path file = work_folder() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

void expect_clean(const std::function<void()>& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

}  // namespace copvk::fuzz
