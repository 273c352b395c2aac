#pragma once
// Workgroup counts: how many groups of b cover a items.
#include <cstdint>

namespace copvk {

inline std::uint32_t div_up(std::uint64_t a, std::uint64_t b) {
  return static_cast<std::uint32_t>((a + b - 1) / b);
}

}  // namespace copvk
