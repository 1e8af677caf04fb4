#include "granum/engine/time_step.hpp"

#include <cmath>

namespace granum {

Real rayleigh_time(Real radius, Real density, Real shear_modulus, Real poisson_ratio) {
  return kPi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

Real hertz_collision_time(Real m_eff, Real r_eff, Real e_eff, Real speed) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
}

}  // namespace granum
