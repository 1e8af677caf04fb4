#pragma once
// Comparison of a computed value with a number printed in the paper. The paper mostly truncates but sometimes
// rounds (shared/data/paper/README.md), so a value matches when rounding OR truncation to the printed number of
// decimals gives the printed number. "<0.00" (a p value) matches any value below 0.005.
#include <cmath>
#include <string>

#include "granum/io/csv_table.hpp"

inline bool matches_print(double value, std::string printed) {
  if (printed.empty()) return false;
  if (printed[0] == '<') {
    double bound = 0;
    if (!granum::io::parse_double(printed.substr(1), bound)) return false;
    // "<0.00": the value rounds to 0.00 (it is below half a unit of the last printed digit).
    const auto dot = printed.find('.');
    const int dec = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
    return value < bound + 0.5 * std::pow(10.0, -dec);
  }
  double p = 0;
  if (!granum::io::parse_double(printed, p)) return false;
  const auto dot = printed.find('.');
  const int dec = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  const double scale = std::pow(10.0, dec);
  const double rounded = std::round(value * scale) / scale;
  const double truncated = std::trunc(value * scale) / scale;
  const double eps = 1e-9 * std::max(1.0, std::abs(p));
  return std::abs(rounded - p) <= eps || std::abs(truncated - p) <= eps;
}
