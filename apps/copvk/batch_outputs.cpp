#include "batch_outputs.h"

#include <algorithm>
#include <iostream>

#include "copvk/engine/error.h"
#include "results/run_files.h"

namespace copvk::cli {

namespace fs = std::filesystem;

std::vector<std::pair<fs::path, fs::path>> batch_outputs(const fs::path& dir) {
  if (!fs::is_directory(dir))
    fail_input(dir.string() + ": expected a batch's output directory (copvk batch -o)");
  std::vector<fs::path> outputs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory() && entry.path().filename().string().front() != '.')
      outputs.push_back(entry.path());
  std::sort(outputs.begin(), outputs.end());
  std::vector<std::pair<fs::path, fs::path>> pairs;
  for (const fs::path& out : outputs) {
    const nlohmann::json done = results::read_done(out);
    if (done.is_object() && done.contains("bundle") && done["bundle"].is_string()) {
      pairs.emplace_back(out, done["bundle"].get<std::string>());
    } else {
      std::cerr << "copvk: warning: " << out.string() << ": left out ("
                << (fs::exists(out / "FAILED") ? "its run failed, see FAILED"
                                               : "no DONE naming its bundle: unfinished")
                << ")\n";
    }
  }
  if (pairs.empty()) fail_input(dir.string() + ": no finished output in it");
  return pairs;
}

}  // namespace copvk::cli
