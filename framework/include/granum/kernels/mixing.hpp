#pragma once
// Material mixing shared by the contact laws (docs/physics.md §1.1, EDEM / LIGGGHTS definitions):
//   1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j,   1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j,   beta = ln e / sqrt(ln^2 e + pi^2).
// R* and m* are per contact (ContactIn::r_eff, m_eff, filled by the engine from the touching spheres and the BODY masses).
#include <cmath>
#include <string>

#include "granum/api/materials.hpp"
#include "granum/core/types.hpp"
#include "granum/diagnostics.hpp"
#include "granum/params.hpp"

// Contact-law eval() functions are forced inline into BatchedContactModel's batch loop (GCC otherwise keeps the
// tangential law out of line: a call per contact and no common subexpressions across the slots).
#if defined(__GNUC__)
#define GRANUM_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define GRANUM_KERNEL_INLINE inline
#endif

namespace granum::kernels {

// sqrt(5/6), the EDEM/LIGGGHTS damping prefactor: gamma = -2 sqrt(5/6) beta sqrt(S m*) (>= 0 since beta <= 0).
inline constexpr Real kSqrt5over6 = 0.91287092917527685576;

inline Real effective_youngs(const Material& a, const Material& b) {
  const Real ea = a.youngs_modulus(), eb = b.youngs_modulus();
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / ea + (1.0 - b.poisson_ratio * b.poisson_ratio) / eb);
}

inline Real effective_shear(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus + (2.0 - b.poisson_ratio) / b.shear_modulus);
}

// beta(e) <= 0; e = 1 gives 0 (no damping).
inline Real damping_beta(Real e) {
  if (e >= 1.0) return 0.0;
  const Real le = std::log(e);
  return le / std::sqrt(le * le + kPi * kPi);
}

// A pair parameter with its schema default when the table does not hold it (unit tests build tables by hand).
inline Real pair_value(const InteractionTable& t, Index a, Index b, const std::string& key, Real def) {
  if (a < 0 || b < 0 || a >= t.n_materials() || b >= t.n_materials()) return def;
  return t.has(a, b, key) ? t.get(a, b, key) : def;
}

inline std::string pair_key(const MaterialTable& m, Index a, Index b, const std::string& key) {
  return "interactions.\"" + m[a].name + "-" + m[b].name + "\"." + key;
}

inline void check_materials(const MaterialTable& m, Index a) {
  const Material& x = m[a];
  if (!(x.shear_modulus > 0) || !(x.density > 0) || !(x.poisson_ratio >= 0 && x.poisson_ratio < 0.5))
    throw ConfigError(SourceLocation{}, "materials." + x.name,
                      "material needs shear_modulus > 0, density > 0 and 0 <= poisson_ratio < 0.5");
}

// Schema entries of the pair parameters (one place, so every law declares them identically).
inline ParamSpec restitution_spec() {
  return ParamSpec::real("restitution", "", "Coefficient of restitution e of the normal impact, in (0, 1]")
      .above(0.0)
      .at_most(1.0)
      .def(ParamValue(Real(0.5)));
}
inline ParamSpec static_friction_spec() {
  return ParamSpec::real("static_friction", "", "Coulomb (static) friction coefficient mu_s")
      .non_negative()
      .def(ParamValue(Real(0.5)));
}
inline ParamSpec rolling_friction_spec() {
  return ParamSpec::real("rolling_friction", "", "Rolling friction coefficient mu_r (dimensionless)")
      .non_negative()
      .def(ParamValue(Real(0.0)));
}

inline Real checked_pair(const MaterialTable& m, const InteractionTable& t, Index a, Index b, const ParamSpec& s) {
  const Real v = pair_value(t, a, b, s.name, std::get<Real>(s.default_value));
  const bool lo_ok = s.min_exclusive ? v > s.min : v >= s.min;
  const bool hi_ok = s.max_exclusive ? v < s.max : v <= s.max;
  if (!std::isfinite(v) || !lo_ok || !hi_ok)
    throw ConfigError(SourceLocation{}, pair_key(m, a, b, s.name), "value out of range " + s.range_str());
  return v;
}

// Merge schemas, keeping the first spec of each name.
inline void merge_schema(ParamSchema& into, const ParamSchema& from) {
  for (const auto& s : from) {
    bool found = false;
    for (const auto& t : into) found = found || t.name == s.name;
    if (!found) into.push_back(s);
  }
}

}  // namespace granum::kernels
