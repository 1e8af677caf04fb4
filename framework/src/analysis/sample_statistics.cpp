// Mean / sample standard deviation (two-pass, numerically stable for the few values an observer collects).
#include "granum/analysis/sample_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace granum {

SampleStatistics sample_statistics(std::span<const Real> v) {
  SampleStatistics s;
  s.n = v.size();
  if (v.empty()) return s;
  for (Real x : v) s.mean += x;
  s.mean /= static_cast<Real>(v.size());
  Real ss = 0;
  for (Real x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<Real>(v.size() - 1)) : 0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

}  // namespace granum
