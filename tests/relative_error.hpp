#pragma once
// |a - b| / |b|: the relative error of a against the reference b, as the tests against analytic values state it.
#include <cmath>

#include "granum/core/types.hpp"

namespace granum::test {

inline Real rel(Real a, Real b) { return std::abs(a - b) / std::abs(b); }

}  // namespace granum::test
