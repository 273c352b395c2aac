#include "seed_bundle.h"

#include <cstdio>
#include <cstdlib>

#include "copvk/engine/error.h"
#include "fuzz_input.h"

namespace copvk::fuzz {

namespace fs = std::filesystem;

const fs::path& seed_bundle_folder() {
  static const fs::path folder = [] {
    const char* seed = std::getenv("COPVK_FUZZ_BUNDLE");
    std::error_code ec;
    if (!seed || !fs::is_regular_file(fs::path(seed) / "hit.json", ec)) {
      std::fprintf(stderr, "set COPVK_FUZZ_BUNDLE to a HIT bundle (scripts/fuzz.sh makes one)\n");
      std::exit(2);
    }
    const fs::path copy = work_folder() / "bundle";
    fs::remove_all(copy, ec);
    fs::copy(seed, copy, fs::copy_options::recursive);
    return copy;
  }();
  return folder;
}

const hit::Bundle& seed_bundle() {
  static const hit::Bundle bundle = [] {
    try {
      return hit::load_bundle(seed_bundle_folder());
    } catch (const Error& e) {
      std::fprintf(stderr, "COPVK_FUZZ_BUNDLE: %s\n", e.what());
      std::exit(2);
    }
  }();
  return bundle;
}

}  // namespace copvk::fuzz
