#pragma once
// Time-step estimates (docs/physics.md §4; EDEM "estimate_simulation_time", LIGGGHTS fix check/timestep/gran).
#include "granum/core/types.hpp"
#include "granum/export.hpp"

namespace granum {

// Rayleigh time T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) of a sphere of radius R (use the smallest sphere).
GRANUM_API Real rayleigh_time(Real radius, Real density, Real shear_modulus, Real poisson_ratio);

// Hertz elastic collision time t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) at impact speed v.
GRANUM_API Real hertz_collision_time(Real m_eff, Real r_eff, Real e_eff, Real speed);

}  // namespace granum
