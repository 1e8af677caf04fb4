#include "granum/study/coding.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace granum::study {

FactorCoding detect_coding(const std::string& name, const std::vector<double>& values) {
  std::vector<double> v = values;
  std::sort(v.begin(), v.end());
  // Distinct levels with a tolerance: CSV values such as 0.15 and 0.1500000001 are the same level.
  const double scale = v.empty() ? 1.0 : std::max(std::abs(v.front()), std::abs(v.back())) + 1e-300;
  std::vector<double> levels;
  for (double x : v)
    if (levels.empty() || std::abs(x - levels.back()) > 1e-9 * scale) levels.push_back(x);
  if (levels.size() < 2)
    throw std::invalid_argument(fmt::format("factor '{}' takes a single value: it cannot be coded", name));
  if (levels.size() == 5) return {name, levels[1], levels[3]};
  return {name, levels.front(), levels.back()};
}

}  // namespace granum::study
