#pragma once
// A pose as the engine takes it: a row-major 4x4 in float.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>

namespace copvk {

inline std::array<float, 16> row_major(const Eigen::Isometry3d& T) {
  std::array<float, 16> out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[std::size_t(4 * r + c)] = float(T.matrix()(r, c));
  return out;
}

}  // namespace copvk
