// cohesion/liquid_bridge (docs/physics.md §10.3). References:
// - the capillary force of the bridge from its own energy, recomputed here from EXACT spherical caps (not the law's
//   parabolic ones): the liquid fills the gap between the two surfaces out to the radius r_c that holds the volume V,
//   the wetted caps (a disk on a wall) carry the energy -gamma cos(theta) A, and F = -dE/dH by central differences;
//   the closed form (Rabinovich et al. 2005) must agree to the order (r_c / R)^2 of the parabolic approximation;
// - the classical touching limit F = 2 pi R gamma cos(theta) (R the harmonic mean; 4 pi r gamma cos(theta) on a wall)
//   and the rupture distance (1 + theta/2) V^(1/3) (Lian et al. 1993);
// - through the engine (a sphere leaving a wall, two spheres leaving each other, zero gravity, undamped Hertz): the
//   speed after rupture from the energy balance with the force integrated numerically (Simpson) over [0, S_c], the
//   largest gap of a captured sphere from the same balance, and no force on a pair that never touched.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "engine_test_helpers.hpp"
#include "granum/engine/composite_contact_model.hpp"
#include "granum/laws/liquid_bridge.hpp"
#include "granum/laws/normal_hertz.hpp"

using namespace granum;
using namespace granum::test;

namespace test_liquid_bridge_cases {

constexpr Real kGamma = 0.072, kThetaDeg = 20;

kernels::CohesionLiquidBridge::Pair bridge_pair(Real volume, Real theta_deg = kThetaDeg) {
  MaterialTable m;
  m.add(material("p", 1e7, 0.3, 1000));
  InteractionTable t(1);
  t.set(0, 0, "surface_tension", kGamma);
  t.set(0, 0, "bridge_volume", volume);
  t.set(0, 0, "contact_angle_deg", theta_deg);
  return kernels::CohesionLiquidBridge{}.mix(m, t, 0, 0);
}

// The law's attraction (> 0) at a gap H (H < 0: an overlap), with the bridge standing.
Real law_force(const kernels::CohesionLiquidBridge::Pair& p, Real ri, Real rj, bool wall, Real gap, Real* energy = nullptr) {
  ContactIn c{};
  c.n = Vec3(0, 0, 1);
  c.v_rel = c.omega_i = c.omega_j = Vec3::Zero();
  c.overlap = -gap;
  c.r_i = ri;
  c.r_j = rj;
  c.r_eff = wall ? ri : ri * rj / (ri + rj);
  c.wall = wall;
  ContactOut o{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0};
  Real h = 1;
  kernels::CohesionLiquidBridge{}.eval(c, o, &h, p, StepContext{});
  if (energy) *energy = o.energy;
  return -o.force.z();
}

// Exact geometry: the gap between the surfaces at distance r from the axis, the wetted area within r_c, the volume.
struct ExactBridge {
  Real r1, r2;  // r2 = inf: a wall
  Real sag(Real R, Real r) const { return std::isinf(R) ? 0 : R - std::sqrt(R * R - r * r); }
  Real cap_area(Real R, Real r) const { return std::isinf(R) ? kPi * r * r : 2 * kPi * R * sag(R, r); }
  Real volume(Real gap, Real rc) const {  // Simpson on [0, rc] of 2 pi r (gap + sag1 + sag2)
    const int n = 2000;
    Real s = 0;
    for (int k = 0; k <= n; ++k) {
      const Real r = rc * k / n, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      s += w * 2 * kPi * r * (gap + sag(r1, r) + sag(r2, r));
    }
    return s * rc / (3 * n);
  }
  // -gamma cos(theta) times the wetted area of the bridge of volume V at this gap
  Real energy(Real V, Real gap) const {
    Real lo = 0, hi = 0.99 * std::min(r1, r2);
    for (int k = 0; k < 200; ++k) (volume(gap, 0.5 * (lo + hi)) < V ? lo : hi) = 0.5 * (lo + hi);
    const Real rc = 0.5 * (lo + hi);
    return -kGamma * std::cos(kThetaDeg * kPi / 180) * (cap_area(r1, rc) + cap_area(r2, rc));
  }
  Real force(Real V, Real gap) const {
    const Real h = 1e-4 * std::cbrt(V);
    return (energy(V, gap + h) - energy(V, gap - h)) / (2 * h);
  }
};

}  // namespace test_liquid_bridge_cases

using namespace test_liquid_bridge_cases;

TEST_CASE("cohesion/liquid_bridge: the capillary force agrees with the energy of the bridge on exact spherical caps",
          "[engine][cohesion][liquid_bridge][verification]") {
  const Real cos_t = std::cos(kThetaDeg * kPi / 180);
  struct Geometry {
    Real r1, r2;
    bool wall;
  };
  for (const Geometry& g : {Geometry{1e-3, 1e-3, false}, Geometry{1e-3, 2.5e-3, false}, Geometry{1e-3, 0, true}}) {
    const Real R = g.wall ? 2 * g.r1 : 2 * g.r1 * g.r2 / (g.r1 + g.r2);  // harmonic mean
    const ExactBridge exact{g.r1, g.wall ? std::numeric_limits<Real>::infinity() : g.r2};
    for (Real v_rel : {1e-5, 1e-4}) {
      const Real V = v_rel * g.r1 * g.r1 * g.r1;
      const auto p = bridge_pair(V);
      INFO("r1 " << g.r1 << " r2 " << g.r2 << " wall " << g.wall << " V/r1^3 " << v_rel);
      // touching: the classical 2 pi R gamma cos(theta), the same at any overlap
      CHECK(law_force(p, g.r1, g.r2, g.wall, 0) == Approx(2 * kPi * R * kGamma * cos_t).epsilon(1e-12));
      CHECK(law_force(p, g.r1, g.r2, g.wall, -1e-6) == Approx(2 * kPi * R * kGamma * cos_t).epsilon(1e-12));
      // rupture distance of Lian et al.
      const Real s_c = (1 + 0.5 * kThetaDeg * kPi / 180) * std::cbrt(V);
      CHECK(p.rupture == Approx(s_c).epsilon(1e-12));
      // across the gap: the exact-cap energy derivative; the closed form's caps are parabolic, so they differ by
      // about (r_c / R)^2, r_c^2 ~ 2 R d: a few per mille at V = 1e-5 r^3, about 1 % at 1e-4 r^3
      const Real tol = v_rel < 5e-5 ? 4e-3 : 1.5e-2;
      for (Real frac : {0.0, 0.1, 0.3, 0.6, 0.9}) {
        const Real gap = frac * s_c + 1e-3 * s_c;
        const Real f_ref = exact.force(V, gap);
        INFO("gap / S_c " << gap / s_c << ": law " << law_force(p, g.r1, g.r2, g.wall, gap) << " N, exact caps " << f_ref);
        CHECK(law_force(p, g.r1, g.r2, g.wall, gap) == Approx(f_ref).epsilon(tol));
      }
    }
  }
}

TEST_CASE("cohesion/liquid_bridge: the stored energy is the potential of the force, zero at rupture, the bridge needs "
          "a touch to form and breaks at S_c",
          "[engine][cohesion][liquid_bridge]") {
  const Real r = 1e-3, V = 1e-4 * r * r * r;
  const auto p = bridge_pair(V);
  for (Real gap : {-2e-6, 0.2 * p.rupture, 0.7 * p.rupture}) {
    const Real h = 1e-6 * p.rupture;
    Real up, um;
    law_force(p, r, r, false, gap + h, &up);
    law_force(p, r, r, false, gap - h, &um);
    INFO("gap " << gap);
    CHECK((up - um) / (2 * h) == Approx(law_force(p, r, r, false, gap)).epsilon(1e-5));  // F = dU/dH
  }
  Real u_end;
  law_force(p, r, r, false, p.rupture * (1 - 1e-12), &u_end);
  CHECK(std::abs(u_end) < 1e-9 * 2 * kPi * r * kGamma * p.rupture);
  // no bridge without a touch; a standing bridge breaks past S_c and stays broken
  ContactIn c{};
  c.n = Vec3(0, 0, 1);
  c.v_rel = c.omega_i = c.omega_j = Vec3::Zero();
  c.r_i = c.r_j = r;
  c.r_eff = r / 2;
  ContactOut o{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0};
  Real flag = 0;
  c.overlap = -0.5 * p.rupture;
  kernels::CohesionLiquidBridge{}.eval(c, o, &flag, p, StepContext{});
  CHECK(o.force.norm() == 0.0);
  CHECK(flag == 0.0);
  c.overlap = 1e-7;
  kernels::CohesionLiquidBridge{}.eval(c, o, &flag, p, StepContext{});
  CHECK(flag == 1.0);
  c.overlap = -1.01 * p.rupture;
  o = ContactOut{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0};
  kernels::CohesionLiquidBridge{}.eval(c, o, &flag, p, StepContext{});
  CHECK(flag == 0.0);
  CHECK(o.force.norm() == 0.0);
  c.overlap = -0.5 * p.rupture;
  kernels::CohesionLiquidBridge{}.eval(c, o, &flag, p, StepContext{});
  CHECK(o.force.norm() == 0.0);
}

namespace test_liquid_bridge_cases {

// A sphere of radius r leaving a wall (or two such spheres leaving each other) in zero gravity, from first touch,
// at relative speed v0; undamped Hertz (e = 1), the bridge of volume V. Runs until the gap is 3 S_c or the time ends.
struct BridgeLeaving {
  Real r = 1e-3, G = 1e7, nu = 0.3, rho = 1000, V = 0;
  bool wall = true;
  std::unique_ptr<Simulation> sim;
  Real m = 0, m_eff = 0, rupture = 0;

  // start_gap < 0: the surfaces overlap by that much (the bridge forms at the first force evaluation)
  BridgeLeaving(bool against_wall, Real volume, Real v0, Real start_gap = -1e-12) : V(volume), wall(against_wall) {
    m = rho * 4.0 / 3.0 * kPi * r * r * r;
    m_eff = wall ? m : m / 2;
    SimulationSetup s;
    s.integrator = verlet();
    const Index mp = s.materials.add(material("p", G, nu, rho));
    s.interactions = InteractionTable(1);
    set_pair(s.interactions, 0, 0, 1.0, 0.0);
    s.interactions.set(0, 0, "surface_tension", kGamma);
    s.interactions.set(0, 0, "bridge_volume", V);
    s.interactions.set(0, 0, "contact_angle_deg", kThetaDeg);
    s.shapes = {sphere_class(r, mp)};
    auto c = std::make_unique<CompositeContactModel>();
    c->add(model(kernels::HertzNormal{}));
    c->add(model(kernels::CohesionLiquidBridge{}));
    s.contact = own<ContactModel>(std::move(c));
    s.gravity = Vec3::Zero();
    s.dt_rayleigh_fraction = 0.05;
    if (wall) s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mp));
    sim = std::make_unique<Simulation>(std::move(s));
    if (wall) {
      sim->add_body(0, Vec3(0, 0, r + start_gap), Quat::Identity(), Vec3(0, 0, v0));
    } else {
      sim->add_body(0, Vec3(0, 0, r + start_gap / 2), Quat::Identity(), Vec3(0, 0, v0 / 2));
      sim->add_body(0, Vec3(0, 0, -r - start_gap / 2), Quat::Identity(), Vec3(0, 0, -v0 / 2));
    }
    rupture = bridge_pair(V).rupture;
  }
  Real gap() const {
    const auto& x = sim->state().bodies.x;
    return wall ? x[0].z() - r : x[0].z() - x[1].z() - 2 * r;
  }
  Real speed() const {
    const auto& v = sim->state().bodies.v;
    return wall ? v[0].z() : v[0].z() - v[1].z();
  }
};

// The work needed to stretch a bridge from touch to rupture, integrating the law's force numerically.
Real rupture_work(Real V, Real R_harmonic_times_half) {
  const auto p = bridge_pair(V);
  const int n = 4000;
  Real s = 0;
  for (int k = 0; k <= n; ++k) {
    const Real gap = p.rupture * k / n, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    const Real R = 2 * R_harmonic_times_half;
    const Real q = V / (kPi * R), d = q / (gap + std::sqrt(gap * gap + 2 * q));
    s += w * p.tension * R * 2 * d / (2 * d + gap);
  }
  return s * p.rupture / (3 * n);
}

}  // namespace test_liquid_bridge_cases

TEST_CASE("a liquid bridge through the engine: escape speed after rupture, the turning gap of a captured sphere, no "
          "bridge without a touch",
          "[engine][cohesion][liquid_bridge][verification]") {
  for (bool wall : {true, false}) {
    const Real r = 1e-3, V = 1e-4 * r * r * r;
    BridgeLeaving probe(wall, V, 0);
    const Real r_eff = wall ? r : r / 2;
    const Real work = rupture_work(V, r_eff);
    const Real v_escape = std::sqrt(2 * work / probe.m_eff);
    INFO((wall ? "sphere and wall" : "two spheres") << ": escape speed " << v_escape << " m/s");
    SECTION(std::string("1.5 x the escape speed: it leaves at sqrt(v0^2 - v_esc^2) ") + (wall ? "(wall)" : "(pair)")) {
      const Real v0 = 1.5 * v_escape;
      BridgeLeaving run(wall, V, v0);
      long long steps = 0;
      while (run.gap() < 3 * run.rupture && steps < 2000000) {
        run.sim->step();
        ++steps;
      }
      REQUIRE(run.gap() >= 3 * run.rupture);
      CHECK(run.speed() == Approx(std::sqrt(v0 * v0 - v_escape * v_escape)).epsilon(2e-3));
      CHECK(run.sim->energies().elastic == 0.0);  // the bridge is gone
    }
    SECTION(std::string("0.8 x the escape speed: captured, it turns at the gap where the bridge holds the energy ") +
            (wall ? "(wall)" : "(pair)")) {
      const Real v0 = 0.8 * v_escape;
      BridgeLeaving run(wall, V, v0);
      // the turning gap: the bridge's work from 0 to H equals the kinetic energy (bisection on the law's force)
      const auto p = bridge_pair(V);
      const auto work_to = [&](Real H) {
        const int n = 2000;
        Real s = 0;
        for (int k = 0; k <= n; ++k) {
          const Real g = H * k / n, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
          s += w * law_force(p, r, wall ? 0 : r, wall, g);
        }
        return s * H / (3 * n);
      };
      const Real ke = 0.5 * run.m_eff * v0 * v0;
      Real lo = 0, hi = p.rupture;
      for (int k = 0; k < 60; ++k) (work_to(0.5 * (lo + hi)) < ke ? lo : hi) = 0.5 * (lo + hi);
      const Real h_turn = 0.5 * (lo + hi);
      Real h_max = 0;
      bool turned = false;
      for (long long k = 0; k < 2000000 && !turned; ++k) {
        run.sim->step();
        h_max = std::max(h_max, run.gap());
        turned = run.speed() < 0;
      }
      REQUIRE(turned);
      CHECK(h_max < p.rupture);
      CHECK(h_max == Approx(h_turn).epsilon(5e-3));
    }
  }
  SECTION("a sphere held near a wall without touching feels no bridge") {
    const Real r = 1e-3, V = 1e-4 * r * r * r;
    const Real rupture = bridge_pair(V).rupture;
    // at half the rupture distance, at rest: the pair is within reach, but never touched
    BridgeLeaving away(true, V, 0, 0.5 * rupture);
    for (int k = 0; k < 2000; ++k) away.sim->step();
    CHECK(away.sim->state().bodies.v[0].norm() == 0.0);
    CHECK(away.sim->n_wall_contacts() == 1);  // within reach: evaluated, with no force
  }
}
