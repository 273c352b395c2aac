// hit.json (apps/hit/load_bundle.cpp) among a real bundle's files: every member, every file it
// names and every check between them.
#include <string>

#include "fuzz_input.h"
#include "hit/bundle.h"
#include "seed_bundle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& folder = copvk::fuzz::seed_bundle_folder();
  copvk::fuzz::write_input("bundle/hit.json", data, size);
  copvk::fuzz::expect_clean([&] { copvk::hit::load_bundle(folder); });
  return 0;
}
