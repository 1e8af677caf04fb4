// Verification (2) energy conservation and (3) oblique impact / tangential restitution.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "engine_test_helpers.hpp"
#include "granum/engine/time_step.hpp"
#include "granum/kernels/mixing.hpp"

using namespace granum;
using namespace granum::test;

TEST_CASE("energy is conserved with e = 1, mu = 0 and velocity Verlet", "[engine][verification]") {
  // Reference: an elastic frictionless system conserves kinetic energy between collisions; velocity Verlet keeps
  // the error at O((dt/t_c)^2) per collision without drift (docs/physics.md §5.3). Criterion: |E - E0|/E0 < 1e-4 over
  // 1e5 steps, measured at contact-free instants, with at least 50 collisions.
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 1e7, 0.3, 1000));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, 1.0, 0.0);
  const Real R = 0.01, L = 0.1;
  s.shapes = {sphere_class(R, mp)};
  s.contact = model(HMNone{});
  s.gravity = Vec3::Zero();
  const Real m = 1000 * 4.0 / 3.0 * kPi * R * R * R;
  const Real e_star = kernels::effective_youngs(s.materials[0], s.materials[0]);
  s.dt = hertz_collision_time(m, R, e_star, 1.5) / 100.0;  // ~100 steps per (fastest) wall collision
  s.integrator = verlet();
  for (int k = 0; k < 3; ++k) {
    Vec3 nrm = Vec3::Zero();
    nrm[k] = 1;
    s.walls.push_back(plane(Vec3::Zero(), nrm, mp));
    s.walls.push_back(plane(Vec3::Constant(L), -nrm, mp));
  }
  Simulation sim(std::move(s));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<Real> u(-1, 1);
  const Vec3 pos[4] = {{0.025, 0.025, 0.025}, {0.075, 0.025, 0.05}, {0.03, 0.07, 0.07}, {0.07, 0.07, 0.03}};
  for (const auto& x : pos) sim.add_body(0, x, Quat::Identity(), Vec3(u(rng), u(rng), u(rng)));
  const Real e0 = sim.energies().total();
  long long collisions = 0;
  bool in_contact = false;
  Real worst = 0;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    const bool c = sim.n_contacts() + sim.n_wall_contacts() > 0;
    if (c && !in_contact) ++collisions;
    in_contact = c;
    if (!c) worst = std::max(worst, std::abs(sim.energies().total() - e0) / e0);
  }
  INFO("collisions " << collisions << ", worst relative energy error " << worst);
  CHECK(collisions > 50);
  CHECK(worst < 1e-4);
  // frictionless: no spin is ever produced
  for (const auto& w : sim.state().bodies.omega) CHECK(w.norm() == 0.0);
}

namespace {

struct Oblique {
  Real et;     // v_t'/v_t of the centre
  Real omega;  // spin after, rad/s (about the axis that makes the sphere roll forward)
  Real jt_over_jn;
};

// Chung & Ooi test 4 material (Al oxide on a rigid plane), mu = 0.092, e = 0.98, |v| = 3.9 m/s at angle theta from
// the normal.
Oblique engine_oblique(Real theta_deg, Real steps = 2000) {
  const Real R = 2.5e-3, E = 380e9, nu = 0.23, rho = 4000, mu = 0.092, e = 0.98, v = 3.9;
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Real G = shear_from_E(E, nu);
  const Index mp = s.materials.add(material("p", G, nu, rho));
  const Index mw = s.materials.add(material("w", G * 1e6, nu, rho));
  s.interactions = InteractionTable(2);
  for (Index a = 0; a < 2; ++a)
    for (Index b = 0; b < 2; ++b) set_pair(s.interactions, a, b, e, mu);
  s.shapes = {sphere_class(R, mp)};
  s.contact = model(HMNone{});
  s.gravity = Vec3::Zero();
  const Real m = rho * 4.0 / 3.0 * kPi * R * R * R;
  const Real th = theta_deg / kDegPerRad;
  const Real vn = v * std::cos(th), vt = v * std::sin(th);
  s.dt = hertz_collision_time(m, R, E / (1 - nu * nu), vn) / steps;
  s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mw));
  Simulation sim(std::move(s));
  sim.add_body(0, Vec3(0, 0, R + 5 * vn * sim.dt()), Quat::Identity(), Vec3(vt, 0, -vn));
  bool started = false;
  for (int k = 0; k < 20 * steps; ++k) {
    sim.step();
    if (sim.n_wall_contacts() > 0) started = true;
    else if (started) break;
  }
  const auto& b = sim.state().bodies;
  const Real I = 0.4 * m * R * R;
  Oblique o;
  o.et = b.v[0].x() / vt;
  o.omega = b.omega[0].y();  // moving along +x on a floor: friction spins it about +y
  const Real jn = m * (b.v[0].z() + vn), jt = m * (vt - b.v[0].x());
  o.jt_over_jn = jt / jn;
  (void)I;
  return o;
}

// Independent 2-D reference: the same Hertz–Mindlin law (LIGGGHTS semantics) for a sphere on a rigid floor written
// as scalar ODEs (normal overlap, tangential spring xi, centre velocity u, spin w about y) and integrated with a step
// 50 x finer. Contact-point slip velocity v_t = u + c w with c = R - delta/2 (spin about +y moves the bottom point
// along -x... here w > 0 means rolling forward: bottom point velocity u - c w). Tests the engine's 3-D
// machinery (lever arms, signs, projection) against it.
Oblique reference_oblique(Real theta_deg) {
  const Real R = 2.5e-3, E = 380e9, nu = 0.23, rho = 4000, mu = 0.092, e = 0.98, v = 3.9;
  const Real G = shear_from_E(E, nu), Gw = G * 1e6, Ew = 2 * Gw * (1 + nu);
  const Real es = 1.0 / ((1 - nu * nu) / E + (1 - nu * nu) / Ew);
  const Real gs = 1.0 / ((2 - nu) / G + (2 - nu) / Gw);
  const Real beta = kernels::damping_beta(e);
  const Real m = rho * 4.0 / 3.0 * kPi * R * R * R, I = 0.4 * m * R * R;
  const Real th = theta_deg / kDegPerRad;
  const Real vn0 = v * std::cos(th), vt0 = v * std::sin(th);
  const Real dt = hertz_collision_time(m, R, es, vn0) / 1e5;
  Real delta = 0, ddot = vn0, u = vt0, w = 0, xi = 0;
  for (long k = 0; k < 10000000; ++k) {
    const Real a = std::sqrt(R * delta);
    const Real sn = 2 * es * a, st = 8 * gs * a;
    Real fn = 4.0 / 3.0 * es * a * delta + 2.0 * kernels::kSqrt5over6 * beta * std::sqrt(sn * m) * (-ddot) * -1.0;
    // fn = F_el - gamma_n v_n with v_n = -ddot and gamma_n = -2 sqrt(5/6) beta sqrt(S_n m)
    fn = 4.0 / 3.0 * es * a * delta - (-2.0 * kernels::kSqrt5over6 * beta * std::sqrt(sn * m)) * (-ddot);
    const Real c = R - 0.5 * delta;
    const Real vslip = u - c * w;
    xi += vslip * dt;
    Real ft = -st * xi;
    const Real fmax = mu * std::abs(fn);
    if (std::abs(ft) > fmax) {
      ft = std::copysign(fmax, ft);
      xi = -ft / st;
    } else {
      ft -= (-2.0 * kernels::kSqrt5over6 * beta * std::sqrt(st * m)) * vslip;
    }
    // semi-implicit Euler
    ddot += -fn / m * dt;
    u += ft / m * dt;
    w += -c * ft / I * dt;  // torque about +y of a force along +x applied at the bottom point: -c F
    delta += ddot * dt;
    if (delta <= 0 && ddot < 0) break;
  }
  Oblique o;
  o.et = u / vt0;
  o.omega = w;
  o.jt_over_jn = m * (vt0 - u) / (m * (vn0 - ddot));
  return o;
}

}  // namespace

TEST_CASE("oblique impact, gross sliding: impulse ratio = mu (Chung & Ooi test 4)", "[engine][verification]") {
  // Reference: Coulomb sliding throughout: e_t = 1 - mu (1+e)/tan(theta) -> 0.783 (40 deg), 0.895 (60), 0.968 (80);
  // omega_after = (5/2) mu (1+e) v_n / R (docs/physics.md §5.1). Criterion: e_t 1 %, omega 2 %, J_t/J_n = mu 1 %.
  const Real mu = 0.092, e = 0.98, R = 2.5e-3, v = 3.9;
  for (Real th : {40.0, 60.0, 80.0}) {
    const Oblique o = engine_oblique(th);
    const Real t = th / kDegPerRad;
    const Real et = 1 - mu * (1 + e) / std::tan(t);
    const Real w = 2.5 * mu * (1 + e) * v * std::cos(t) / R;
    INFO("theta " << th << ": e_t " << o.et << " (ref " << et << "), omega " << o.omega << " (ref " << w << ")");
    CHECK(o.et == Approx(et).epsilon(0.01));
    CHECK(o.omega == Approx(w).epsilon(0.02));
    CHECK(o.jt_over_jn == Approx(mu).epsilon(0.01));
  }
}

TEST_CASE("oblique impact, sticking regime: matches an independent Mindlin (no-slip) integration",
          "[engine][verification]") {
  // Reference: the same law integrated as scalar ODEs with a 50x finer step (reference_oblique). At small angles
  // the contact sticks for most of the impact (J_t/J_n < mu) and e_t drops below the rigid rolling limit 5/7
  // (tangential elastic rebound, Mindlin). Criterion: e_t and omega within 2 % (of v_t resp. of omega's scale).
  for (Real th : {5.0, 15.0, 25.0}) {
    const Oblique o = engine_oblique(th);
    const Oblique r = reference_oblique(th);
    INFO("theta " << th << ": engine e_t " << o.et << " omega " << o.omega << " J_t/J_n " << o.jt_over_jn
                  << " | reference e_t " << r.et << " omega " << r.omega << " J_t/J_n " << r.jt_over_jn);
    CHECK(o.et == Approx(r.et).margin(0.02));
    CHECK(o.omega == Approx(r.omega).epsilon(0.02));
    CHECK(o.jt_over_jn < 0.092);
  }
}
