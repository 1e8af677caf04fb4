#pragma once
// Mean and spread of repeated measurements (the paper averages four AOR pictures per run).
#include <span>

#include "granum/core/types.hpp"

namespace granum {

struct SampleStatistics {
  std::size_t n = 0;
  Real mean = 0;
  Real stddev = 0;  // sample standard deviation (n − 1 in the denominator); 0 for n < 2
  Real min = 0, max = 0;
};

SampleStatistics sample_statistics(std::span<const Real> values);  // n = 0 → all zeros

}  // namespace granum
