#pragma once
// The generator's random numbers, fully specified here (SplitMix64 and Box–Muller) so that a
// seed gives the same bundle with any standard library: std::*_distribution are free to differ
// between implementations.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace copvk::synth {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // An integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : next() % n; }
  double normal() {
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }
  // An independent stream for one purpose, so that adding draws elsewhere changes nothing here.
  Random fork(std::uint64_t purpose) { return Random(next() ^ (purpose * 0xd1b54a32d192ed03ull)); }

 private:
  std::uint64_t state_;
};

}  // namespace copvk::synth
