// Largest-remainder class counts and a library-independent seeded shuffle.
#include "granum/geometry/size_classes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace granum {

std::vector<std::size_t> largest_remainder_counts(std::span<const Real> fractions, std::size_t total) {
  if (fractions.empty()) throw std::invalid_argument("largest_remainder_counts: no classes");
  Real sum = 0;
  for (Real f : fractions) {
    if (!(f >= 0) || !std::isfinite(f))
      throw std::invalid_argument("largest_remainder_counts: fractions must be finite and >= 0");
    sum += f;
  }
  if (!(sum > 0)) throw std::invalid_argument("largest_remainder_counts: fractions sum to zero");
  const std::size_t n = fractions.size();
  std::vector<std::size_t> counts(n);
  std::vector<long long> rem_key(n);  // remainder quantised to 1e-9 so that 0.5 vs 0.4999999999 ties
  std::size_t assigned = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Real quota = static_cast<Real>(total) * fractions[i] / sum;
    Real fl = std::floor(quota);
    Real rem = quota - fl;
    if (rem > 1 - 1e-9) {  // quota like 25.9999999999 from round-off is really 26
      fl += 1;
      rem = 0;
    }
    counts[i] = static_cast<std::size_t>(fl);
    rem_key[i] = std::llround(rem * 1e9);
    assigned += counts[i];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rem_key[a] > rem_key[b]; });
  // Round-off could in principle over-assign by one; take from the smallest remainders then.
  for (std::size_t t = 0; assigned > total; ++t, --assigned) --counts[order[n - 1 - (t % n)]];
  for (std::size_t t = 0; assigned < total; ++t, ++assigned) ++counts[order[t % n]];
  return counts;
}

std::vector<std::size_t> shuffled_class_sequence(std::span<const std::size_t> counts, std::uint64_t seed) {
  std::vector<std::size_t> seq;
  seq.reserve(std::accumulate(counts.begin(), counts.end(), std::size_t{0}));
  for (std::size_t c = 0; c < counts.size(); ++c) seq.insert(seq.end(), counts[c], c);
  std::mt19937_64 rng(seed);  // the engine of mt19937_64 is fully specified by the standard
  auto uniform_below = [&rng](std::uint64_t bound) {  // unbiased integer in [0, bound)
    const std::uint64_t limit = UINT64_MAX - (UINT64_MAX % bound);
    std::uint64_t x;
    do x = rng();
    while (x >= limit);
    return x % bound;
  };
  for (std::size_t i = seq.size(); i > 1; --i) std::swap(seq[i - 1], seq[uniform_below(i)]);
  return seq;
}

}  // namespace granum
