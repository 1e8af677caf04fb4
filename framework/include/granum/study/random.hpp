#pragma once
// Platform-independent random numbers: std::uniform_*_distribution are implementation-defined, so seeded
// designs would differ between standard libraries. These helpers only use the raw std::mt19937_64 output.
#include <cstdint>
#include <random>
#include <vector>

namespace granum::study {

// Uniform in [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, n) by rejection (no modulo bias).
inline std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t r;
  do { r = rng(); } while (r >= limit);
  return r % n;
}

// Fisher-Yates shuffle.
template <class T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[uniform_below(rng, i)]);
}

}  // namespace granum::study
