// Instability detection. A DEM run that goes unstable usually does so in one of four ways, each with a
// typical cause, and the error says which: a non-finite state (time step far above the stable one), an overlap
// deeper than a fraction of the radius (contacts too soft for the load or impact speed, or too large a step), a
// body outside the domain (it tunnelled through a wall), or the kinetic energy jumping far beyond what gravity can
// supply (numerical energy gain from too large a step or too little damping).
#include <fmt/format.h>

#include "granum/diagnostics.hpp"
#include "simulation_impl.hpp"

namespace granum {

namespace {

std::string vec(const Vec3& x) { return fmt::format("({:.4g}, {:.4g}, {:.4g}) m", x.x(), x.y(), x.z()); }

}  // namespace

void Simulation::Impl::define_domain() {
  Vec3 lo = Vec3::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
  bool any_wall = false;
  for (const Wall* w : wall_ptrs) {
    const WallMesh mesh = w->mesh();
    for (const Vec3& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      any_wall = true;
    }
  }
  if (!any_wall) return;  // nothing bounds the particles: no domain check
  for (const Vec3& x : st.bodies.x) {
    if (!x.allFinite()) continue;
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const Real grow = s.checks.domain_margin * (hi - lo).norm() + 2 * r_max;
  domain_lo = lo - Vec3::Constant(grow);
  domain_hi = hi + Vec3::Constant(grow);
}

void Simulation::Impl::maybe_check(bool force) const {
  if (!force && (s.checks.every <= 0 || step % s.checks.every != 0)) return;
  const auto& b = st.bodies;
  const auto& sp = st.spheres;
  const std::string when = fmt::format("step {} (t = {:.6g} s)", step, time);
  const std::string dt_note =
      fmt::format("the time step is {:.1f} % of the Rayleigh time {:.3g} s", 100.0 * dt / t_rayleigh, t_rayleigh);
  // Bodies are named by id (the order they were added in): a renumbering (reorder_every) does not change it.
  // 1. non-finite state
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.x[k].allFinite() && b.v[k].allFinite() && b.L[k].allFinite() && b.q[k].coeffs().allFinite()) continue;
    throw SimulationError(fmt::format(
        "{}: body {} has a non-finite state (last position {}). Likely cause: an unstable time step ({}; use 0.1-0.3 "
        "of it), or bodies inserted overlapping",
        when, b.id[k], vec(b.x[k]), dt_note));
  }
  // 2. a body outside the domain
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3& x = b.x[k];
    if ((x.array() >= domain_lo.array()).all() && (x.array() <= domain_hi.array()).all()) continue;
    throw SimulationError(fmt::format(
        "{}: body {} at {} left the domain [{} .. {}] (the walls' bounding box and the initial bed, with margin). "
        "Likely cause: it passed through a wall: a step too large for the wall contact ({}), a gap in a wall mesh, "
        "or a wall moving faster than the contact can push",
        when, b.id[k], vec(x), vec(domain_lo), vec(domain_hi), dt_note));
  }
  // 3. an overlap beyond a fraction of the radius
  Real worst = 0;
  std::size_t worst_slot = 0;
  const std::size_t np = pi.size();
  for (std::size_t k = 0; k < touch.size(); ++k) {
    if (touch[k] != 1) continue;
    Real frac = 0;
    if (k < np) {
      const std::size_t i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
      const Real ov = sp.radius[i] + sp.radius[j] - (sp.x[i] - sp.x[j]).norm();
      frac = ov / std::min(sp.radius[i], sp.radius[j]);
    } else {
      const std::size_t w = k - np;
      frac = wg[w].overlap / sp.radius[static_cast<std::size_t>(wc[w].sphere)];
    }
    if (frac > worst) {
      worst = frac;
      worst_slot = k;
    }
  }
  if (worst > s.checks.max_overlap_fraction) {
    if (worst_slot < np) {
      const std::size_t i = static_cast<std::size_t>(pi[worst_slot]), j = static_cast<std::size_t>(pj[worst_slot]);
      throw SimulationError(fmt::format(
          "{}: spheres {} (body {}) and {} (body {}) at {} overlap by {:.0f} % of the smaller radius (limit {:.0f} %). "
          "Likely cause: contacts too soft for the load or the impact speed (raise the shear modulus), or too large "
          "a time step ({})",
          when, i, b.id[static_cast<std::size_t>(sp.body[i])], j, b.id[static_cast<std::size_t>(sp.body[j])], vec(sp.x[i]), 100 * worst, 100 * s.checks.max_overlap_fraction,
          dt_note));
    }
    const std::size_t w = worst_slot - np;
    std::size_t wi = 0;
    while (w >= wall_begin[wi + 1]) ++wi;
    const std::size_t i = static_cast<std::size_t>(wc[w].sphere);
    const auto& parts = wall_ptrs[wi]->parts();
    const std::size_t part = static_cast<std::size_t>(wg[w].part);
    throw SimulationError(fmt::format(
        "{}: sphere {} (body {}) at {} penetrates wall '{}'{} by {:.0f} % of its radius (limit {:.0f} %). Likely "
        "cause: wall penetration: the wall material is too soft for the load, the wall moves too fast, or the time "
        "step is too large ({})",
        when, i, b.id[static_cast<std::size_t>(sp.body[i])], vec(sp.x[i]), s.wall_names[wi], part < parts.size() ? " (" + parts[part].name + ")" : "",
        100 * worst, 100 * s.checks.max_overlap_fraction, dt_note));
  }
  // 4. a kinetic-energy jump beyond what falling through the whole domain could supply
  Real ke = 0, mass = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    ke += 0.5 * b.mass[k] * b.v[k].squaredNorm() + 0.5 * b.L[k].dot(b.omega[k]);
    mass += b.mass[k];
  }
  const Real height = domain_lo.allFinite() ? (domain_hi - domain_lo).norm() : 0;
  const Real supply = mass * s.gravity.norm() * height;
  if (ke_last >= 0 && height > 0 && ke > s.checks.energy_jump * ke_last && ke > supply) {
    throw SimulationError(fmt::format(
        "{}: the kinetic energy rose from {:.3g} J to {:.3g} J in {} steps, more than the bed gains falling the "
        "domain's diagonal ({:.3g} J). Likely cause: numerical energy gain: too large a time step ({}) or too little "
        "damping (restitution close to 1 with stiff contacts)",
        when, ke_last, ke, step - ke_last_step, supply, dt_note));
  }
  ke_last = ke;
  ke_last_step = step;
}

void Simulation::Impl::maybe_checkpoint(const Simulation& self) const {
  if (checkpoint_every <= 0 || !s.checkpoint || step % checkpoint_every != 0) return;
  maybe_check(true);  // never save a broken state: the last checkpoint on disk stays the last good one
  s.checkpoint(self);
}

void Simulation::check_health() const { p_->maybe_check(true); }

}  // namespace granum
