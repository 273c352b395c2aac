// The stable-grasp priors file (apps/cop/grasp_priors_file.cpp).
#include "cop/grasp_priors_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = copvk::fuzz::write_input("priors.json", data, size);
  copvk::fuzz::expect_clean([&] {
    const auto priors = copvk::cop::read_grasp_priors(file);
    copvk::cop::find_grasp_priors(priors, "mug", "right");
  });
  return 0;
}
