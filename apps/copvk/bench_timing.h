#pragma once
#include <algorithm>
#include <chrono>
#include <vector>

namespace copvk::cli {
// Median wall time of `repeat` runs of f, in milliseconds.
template <class F>
double median_ms(int repeat, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}
}  // namespace copvk::cli
