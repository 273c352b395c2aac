// The stable-grasp priors file (apps/cop/grasp_priors_file.cpp).
#include "fuzz_input.h"
#include "hit/grasp_priors_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = copvk::fuzz::write_input("priors.json", data, size);
  copvk::fuzz::expect_clean([&] {
    const auto priors = copvk::hit::read_grasp_priors(file);
    copvk::cop::find_grasp_priors(priors, "mug", "right");
  });
  return 0;
}
