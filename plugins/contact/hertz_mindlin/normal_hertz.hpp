#pragma once
// normal/hertz (docs/physics.md §0 step 3, §1.2; EDEM "Hertz-Mindlin (no slip)", LIGGGHTS normal_model_hertz.h):
//   a = sqrt(R* delta), S_n = 2 E* a, F_el = 4/3 E* a delta,
//   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) (>= 0), F_n = F_el - gamma_n v_n   (v_n = v_rel . n < 0 on approach).
// The attractive tail near separation is allowed (EDEM/LIGGGHTS default: realised COR = e exactly); the option
// limit_force clamps F_n >= 0 (the COR then follows the mapping of §1.2).
#include "granum/api/contact_model.hpp"
#include "granum/kernels/lanes.hpp"
#include "granum/kernels/mixing.hpp"

namespace granum::kernels {

struct HertzNormal {
  static constexpr ContactSlot kSlot = ContactSlot::normal;
  static constexpr int kHistory = 0;
  static constexpr const char* kName = "normal/hertz";

  bool limit_force = false;

  struct Pair {
    Real e_star = 0;  // Pa
    Real beta = 0;    // <= 0
  };

  static ParamSchema options() {
    return {ParamSpec::boolean("limit_force", "Clamp the normal force to F_n >= 0 (no attractive damping tail)")
                .def(ParamValue(false))};
  }
  static ParamSchema pair_params() { return {restitution_spec()}; }

  Pair mix(const MaterialTable& m, const InteractionTable& t, Index a, Index b) const {
    check_materials(m, a);
    check_materials(m, b);
    return Pair{effective_youngs(m[a], m[b]), damping_beta(checked_pair(m, t, a, b, restitution_spec()))};
  }

  GRANUM_KERNEL_INLINE void eval(const ContactIn& c, ContactOut& o, Real* /*history*/, const Pair& p,
                   const StepContext& /*ctx*/) const {
    const Real a = std::sqrt(c.r_eff * c.overlap);
    const Real sn = 2.0 * p.e_star * a;
    const Real f_el = (4.0 / 3.0) * p.e_star * a * c.overlap;
    const Real gamma_n = -2.0 * kSqrt5over6 * p.beta * std::sqrt(sn * c.m_eff);
    const Real vn = c.v_rel.dot(c.n);
    Real fn = f_el - gamma_n * vn;
    if (limit_force && fn < 0) fn = 0;
    o.force += fn * c.n;
    o.fn = fn;
    o.fn_elastic = f_el;
    o.energy += 0.4 * f_el * c.overlap;  // integral of (4/3) E* sqrt(R) d^(3/2) = (2/5) F_el d
  }

  // eval() over kLanes contacts (lanes.hpp): the same operations in the same order.
  GRANUM_KERNEL_INLINE void eval_lanes(const ContactLanes& c, OutLanes& o, Real* const* /*history*/,
                                       const Pair* const* p, const StepContext& /*ctx*/) const {
    const LReal e_star = pair_field(p, &Pair::e_star), beta = pair_field(p, &Pair::beta);
    const LReal a = stdx::sqrt(c.r_eff * c.overlap);
    const LReal sn = 2.0 * e_star * a;
    const LReal f_el = (4.0 / 3.0) * e_star * a * c.overlap;
    const LReal gamma_n = -2.0 * kSqrt5over6 * beta * stdx::sqrt(sn * c.m_eff);
    const LReal vn = c.v_rel.dot(c.n);
    LReal fn = f_el - gamma_n * vn;
    if (limit_force) stdx::where(fn < 0.0, fn) = 0.0;
    o.force += fn * c.n;
    o.fn = fn;
    o.fn_elastic = f_el;
    o.energy += 0.4 * f_el * c.overlap;
  }
};

}  // namespace granum::kernels
