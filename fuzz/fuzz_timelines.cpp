// The authors' published EPIC-HIT and HOT3D-HIT timeline files
// (apps/hit/published_timelines.cpp).
#include "fuzz_input.h"
#include "hit/published_timelines.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = copvk::fuzz::write_input("timelines.json", data, size);
  copvk::fuzz::expect_clean([&] {
    copvk::hit::TimelineAdjustments adjustments;
    copvk::hit::read_published_timelines(file, &adjustments);
  });
  return 0;
}
