// A run's poses.json against the bundle it names (apps/results/read_poses.cpp), as `eval`
// reads it.
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "results/read_poses.h"
#include "seed_bundle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& bundle = copvk::fuzz::seed_bundle();
  static const std::string sha256 = copvk::hit::bundle_sha256(bundle);
  const auto file = copvk::fuzz::write_input("poses.json", data, size);
  std::vector<std::string> warnings;
  copvk::fuzz::expect_clean(
      [&] { copvk::results::read_poses_json(file, bundle, sha256, warnings); });
  return 0;
}
