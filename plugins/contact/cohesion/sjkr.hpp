#pragma once
// cohesion/sjkr: simplified JKR cohesion (LIGGGHTS cohesion sjkr; Johnson, Kendall & Roberts 1971 reduced to a
// force per contact area). Between two touching spheres the force is
//   F_c = k_c A,  A = pi a^2,  a^2 = ((r_i + r_j)^2 - d^2) (d^2 - (r_i - r_j)^2) / (4 d^2),  d = r_i + r_j - delta
// (a is the radius of the circle where the two undeformed spheres intersect; against a wall a^2 = 2 r delta - delta^2),
// attractive (along -n on i), with k_c the pair's cohesion_energy_density (J/m^3). It acts only while the spheres
// overlap: the force vanishes at first touch and at separation, so the contact needs no margin and no history.
// The normal force the friction and rolling laws see (ContactOut::fn) is the normal slot's, without cohesion.
// Stored energy: the cohesive potential -k_c pi * integral_0^delta a^2 (Simpson's rule on [0, delta]; a^2 is smooth).
//
// On a Hertz contact (sphere on a plane, a^2 ~ 2 R delta) the attraction minus the elastic force,
// k_c 2 pi R delta - (4/3) E* sqrt(R) delta^(3/2), peaks at delta* = (pi k_c sqrt(R) / E*)^2 with the pull-off force
// F_po = (2/3) pi^3 R^2 k_c^3 / E*^2 (tests/unit/engine/test_cohesion.cpp checks a hanging sphere against it).
#include <cmath>

#include "granum/api/contact_model.hpp"
#include "granum/kernels/mixing.hpp"

namespace granum::kernels {

inline ParamSpec cohesion_energy_density_spec() {
  return ParamSpec::real("cohesion_energy_density", "J/m^3",
                         "Cohesion energy density k_c of the pair (SJKR): attraction k_c times the contact area")
      .non_negative()
      .def(ParamValue(Real(0.0)));
}

// a^2 of two spheres (r_j = 0: a sphere and a wall) that overlap by delta.
inline Real sjkr_contact_radius2(Real r_i, Real r_j, bool wall, Real delta) {
  if (wall) return std::max<Real>(0, 2 * r_i * delta - delta * delta);
  const Real d = r_i + r_j - delta;
  const Real s = r_i + r_j, t = r_i - r_j;
  return std::max<Real>(0, (s * s - d * d) * (d * d - t * t) / (4 * d * d));
}

struct CohesionSjkr {
  static constexpr ContactSlot kSlot = ContactSlot::cohesion;
  static constexpr int kHistory = 0;
  static constexpr const char* kName = "cohesion/sjkr";

  struct Pair {
    Real k_c = 0;  // J/m^3
  };

  static ParamSchema options() { return {}; }
  static ParamSchema pair_params() { return {cohesion_energy_density_spec()}; }

  Pair mix(const MaterialTable& m, const InteractionTable& t, Index a, Index b) const {
    return Pair{checked_pair(m, t, a, b, cohesion_energy_density_spec())};
  }

  GRANUM_KERNEL_INLINE void eval(const ContactIn& c, ContactOut& o, Real*, const Pair& p, const StepContext&) const {
    if (p.k_c == 0) return;
    const Real a2 = sjkr_contact_radius2(c.r_i, c.r_j, c.wall, c.overlap);
    o.force -= (p.k_c * kPi * a2) * c.n;
    const Real a2_half = sjkr_contact_radius2(c.r_i, c.r_j, c.wall, 0.5 * c.overlap);
    o.energy -= p.k_c * kPi * c.overlap / 6 * (4 * a2_half + a2);
  }
};

}  // namespace granum::kernels
