// A hand's topology file (apps/hit/hand_topology.cpp).
#include "fuzz_input.h"
#include "hit/hand_topology.h"
#include "hit/problems.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = copvk::fuzz::write_input("hand_topology.json", data, size);
  copvk::fuzz::expect_clean([&] {
    copvk::hit::Problems problems;
    const auto topology = copvk::hit::read_hand_topology(file, file, problems);
    if (topology) copvk::hit::largest_index(*topology);
  });
  return 0;
}
