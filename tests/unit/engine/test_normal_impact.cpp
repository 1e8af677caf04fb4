// Verification (1): normal impact, sphere–sphere and sphere–wall, Hertz + damping (docs/physics.md §1.2, §5.1).
#include <catch2/catch.hpp>
#include <cmath>

#include "engine_test_helpers.hpp"
#include "granum/engine/time_step.hpp"
#include "granum/kernels/mixing.hpp"

using namespace granum;
using namespace granum::test;

namespace {

struct Impact {
  Real e_out = 0;      // realised restitution
  Real t_c = 0;        // contact duration, s
  Real delta_max = 0;  // m
  Real f_max = 0;      // N
  Real t_ref = 0;      // 2.87 (m*^2/(R* E*^2 v))^(1/5)
};

// Head-on impact at relative speed v. Sphere–sphere: two identical spheres at +-v/2. Sphere–wall: a plane of a
// 1e6 times stiffer material (rigid for E* to 1e-6).
Impact impact(Real R, Real E, Real nu, Real rho, Real v, Real e, bool clamp, bool wall, Real steps = 2000,
              bool use_euler = false) {
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Real G = shear_from_E(E, nu);
  const Index mp = s.materials.add(material("p", G, nu, rho));
  const Index mw = s.materials.add(material("wall", G * 1e6, nu, rho));
  s.interactions = InteractionTable(2);
  for (Index a = 0; a < 2; ++a)
    for (Index b = 0; b < 2; ++b) set_pair(s.interactions, a, b, e, 0.0);
  s.shapes = {sphere_class(R, mp)};
  HMNone law;
  law.normal.limit_force = clamp;
  s.contact = model(law);
  const Real m = rho * 4.0 / 3.0 * kPi * R * R * R;
  const Real m_eff = wall ? m : 0.5 * m, r_eff = wall ? R : 0.5 * R;
  const Real e_star = kernels::effective_youngs(s.materials[mp], s.materials[wall ? mw : mp]);
  Impact out;
  out.t_ref = hertz_collision_time(m_eff, r_eff, e_star, v);
  s.dt = out.t_ref / steps;
  s.gravity = Vec3::Zero();
  s.integrator = use_euler ? euler() : verlet();
  if (wall) s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mw));
  Simulation sim(std::move(s));
  const Real gap = 20 * v * sim.dt();
  if (wall) {
    sim.add_body(0, Vec3(0, 0, R + gap), Quat::Identity(), Vec3(0, 0, -v));
  } else {
    sim.add_body(0, Vec3(-R - 0.5 * gap, 0, 0), Quat::Identity(), Vec3(0.5 * v, 0, 0));
    sim.add_body(0, Vec3(R + 0.5 * gap, 0, 0), Quat::Identity(), Vec3(-0.5 * v, 0, 0));
  }
  bool started = false;
  long long n_touch = 0;
  for (long long k = 0; k < 100 * static_cast<long long>(steps); ++k) {
    sim.step();
    const long long c = sim.n_contacts() + sim.n_wall_contacts();
    if (c > 0) {
      started = true;
      ++n_touch;
      for (const auto& r : sim.contacts()) {
        out.delta_max = std::max(out.delta_max, r.overlap);
        out.f_max = std::max(out.f_max, r.force.norm());
      }
    } else if (started) {
      break;
    }
  }
  REQUIRE(started);
  out.t_c = static_cast<Real>(n_touch) * sim.dt();
  const auto& b = sim.state().bodies;
  out.e_out = wall ? b.v[0].z() / v : (b.v[1].x() - b.v[0].x()) / v;
  return out;
}

}  // namespace

TEST_CASE("normal impact: realised COR equals the input without the clamp (sphere-sphere and sphere-wall)",
          "[engine][verification]") {
  // Reference: docs/physics.md §1.2 — with gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) and the attractive tail allowed,
  // e_out = e for every e (checked there with RK4 to < 1e-6). Criterion: 1 %.
  const Real R = 0.575e-3, G = 1.13e7, nu = 0.22, rho = 1370;  // the paper's wheat (docs/physics.md §5.2)
  for (Real e : {0.2, 0.4, 0.6, 0.9}) {
    for (bool wall : {false, true}) {
      const Impact r = impact(R, 2 * G * (1 + nu), nu, rho, 0.5, e, false, wall);
      INFO("e = " << e << " wall = " << wall << " e_out = " << r.e_out);
      CHECK(r.e_out == Approx(e).epsilon(0.01));
    }
  }
  // EDEM's first-order Euler gives the same within 1 % at 2000 steps per contact.
  const Impact eu = impact(R, 2 * G * (1 + nu), nu, rho, 0.5, 0.4, false, true, 2000, true);
  CHECK(eu.e_out == Approx(0.4).epsilon(0.01));
}

TEST_CASE("normal impact with the F_n >= 0 clamp follows the clamp mapping of docs/physics.md §1.2", "[engine][verification]") {
  // Reference: docs/physics.md §1.2 (RK4 of the clamped ODE): e_in -> e_out 0.2 -> 0.325, 0.4 -> 0.472, 0.6 -> 0.632,
  // 0.9 -> 0.902. Criterion: 2 %.
  const std::vector<std::pair<Real, Real>> map{{0.2, 0.325}, {0.4, 0.472}, {0.6, 0.632}, {0.9, 0.902}};
  for (auto [ein, eout] : map) {
    for (bool wall : {false, true}) {
      const Impact r = impact(1e-3, 5e7, 0.25, 2500, 1.0, ein, true, wall);
      INFO("e_in = " << ein << " wall = " << wall << " e_out = " << r.e_out);
      CHECK(r.e_out == Approx(eout).epsilon(0.02));
    }
  }
}

TEST_CASE("elastic contact duration matches the Hertz collision time", "[engine][verification]") {
  // Reference: t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (docs/physics.md §4; exact constant 2.868). Criterion: 3 %.
  for (bool wall : {false, true}) {
    const Impact r = impact(2e-3, 1e8, 0.3, 1500, 0.7, 1.0, false, wall);
    INFO("wall = " << wall << " t_c = " << r.t_c << " ref = " << r.t_ref);
    CHECK(r.t_c == Approx(r.t_ref).epsilon(0.03));
    CHECK(r.e_out == Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("Chung & Ooi tests 1-3: maximum overlap, force and duration", "[engine][verification]") {
  // Reference: docs/physics.md §5.1 table (Hertz, elastic; rigid wall for tests 2 and 3). Criterion: 2 %.
  struct Case { const char* name; Real R, E, nu, rho, v; bool wall; Real d_um, f_N, tc_us; };
  const std::vector<Case> cases{
      {"1 glass", 0.01, 48e9, 0.20, 2800, 20.0, false, 274.1, 10.70e3, 40.3},
      {"1 limestone", 0.01, 20e9, 0.25, 2500, 20.0, false, 368.3, 7.11e3, 54.2},
      {"2 Al alloy", 0.1, 70e9, 0.30, 2699, 0.2, true, 49.7, 11.37e3, 732},
      {"2 Mg alloy", 0.1, 40e9, 0.35, 1800, 0.2, true, 52.1, 7.23e3, 767},
      {"3 Al oxide", 2.5e-3, 380e9, 0.23, 4000, 3.9, true, 8.09, 615, 6.10},
      {"3 cast iron", 2.5e-3, 100e9, 0.25, 7000, 3.9, true, 17.2, 507, 13.0},
  };
  for (const auto& c : cases) {
    const Impact r = impact(c.R, c.E, c.nu, c.rho, c.v, 1.0, false, c.wall, 1000);
    INFO(c.name << ": delta_max " << r.delta_max * 1e6 << " um, F_max " << r.f_max << " N, t_c " << r.t_c * 1e6
                << " us");
    CHECK(r.delta_max * 1e6 == Approx(c.d_um).epsilon(0.02));
    CHECK(r.f_max == Approx(c.f_N).epsilon(0.02));
    CHECK(r.t_c * 1e6 == Approx(c.tc_us).epsilon(0.02));
  }
  // Test 3: with damping, measured e = input e (no clamp).
  for (Real e : {0.3, 0.7}) {
    const Impact r = impact(2.5e-3, 380e9, 0.23, 4000, 3.9, e, false, true, 1000);
    CHECK(r.e_out == Approx(e).epsilon(0.01));
  }
}
