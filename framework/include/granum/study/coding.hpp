#pragma once
// Coding of factors: x_coded = (x - centre) / half_range with the factorial levels at -1 and +1, as in
// Design-Expert's "coded factors". Equation 15 of the paper is in these units.
#include <string>
#include <vector>

namespace granum::study {

struct FactorCoding {
  std::string name;
  double low = -1.0;   // actual value at coded -1
  double high = 1.0;   // actual value at coded +1
  double center() const { return 0.5 * (low + high); }
  double half_range() const { return 0.5 * (high - low); }
  double code(double actual) const { return (actual - center()) / half_range(); }
  double decode(double coded) const { return center() + coded * half_range(); }
};

// Coding detected from the values a factor takes in a design: with exactly 5 distinct levels (a central
// composite design, -a, -1, 0, +1, +a) the factorial levels are the second-smallest and second-largest values;
// otherwise they are min and max. Throws std::invalid_argument when the factor is constant.
FactorCoding detect_coding(const std::string& name, const std::vector<double>& values);

}  // namespace granum::study
