#pragma once
// Realised class counts from class fractions, and a reproducible random order of the classes. Largest-remainder
// rounding (not independent draws) so that N particles reproduce the fractions as exactly as integers allow
// (the paper's 80 measured seeds give exactly 3, 10, 26, 12, 20, 6, 3).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

// Counts summing exactly to `total`. Fractions may be in any unit (percent or 0–1): they are normalised by their
// sum. Each class gets floor(quota); the leftover units go to the largest remainders, ties (remainders equal to 1e-9)
// broken by the lower class index — deterministic. Throws std::invalid_argument on negative/non-finite fractions or
// a zero sum.
std::vector<std::size_t> largest_remainder_counts(std::span<const Real> fractions, std::size_t total);

// The sequence [0 × counts[0], 1 × counts[1], ...] shuffled by a Fisher–Yates shuffle driven by std::mt19937_64(seed)
// with unbiased rejection sampling written out here: std::shuffle and std::uniform_int_distribution are
// implementation-defined, so the same seed gives the same sequence with any standard library.
std::vector<std::size_t> shuffled_class_sequence(std::span<const std::size_t> counts, std::uint64_t seed);

}  // namespace granum
