// cohesion/jkr over normal/hertz (docs/physics.md §10.2). References (Johnson, Kendall & Roberts 1971; Johnson,
// Contact Mechanics, 1985, §5.5), each computed here from the JKR relations delta(a), F(a) in closed form, never
// from the law's solver:
// - at every contact radius a the Hertz slot plus this slot give F_JKR(a) at the overlap delta(a);
// - zero load at a0^3 = 9 pi w R^2 / (2 E*); the force at first touch -(4/3) pi w R; the largest pull along the
//   bonded branch -(3/2) pi w R; the neck breaks at delta_c = -(3/4)(pi^2 w^2 R / E*^2)^(1/3), pulling -(5/6) pi w R;
// - the stored energy is the potential of the force (F = dU/d(delta)), zero at the break;
// - through the engine: a sphere below a ceiling hangs when (3/2) pi w R exceeds its weight (1.25 x) and settles where
//   F_JKR(a) = -m g on the stable branch, and falls at 0.8 x.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine_test_helpers.hpp"
#include "granum/engine/composite_contact_model.hpp"
#include "granum/laws/jkr.hpp"

using namespace granum;
using namespace granum::test;

namespace test_jkr_cases {

struct JkrRelations {
  Real w, e_star, R;
  Real delta(Real a) const { return a * a / R - std::sqrt(2 * kPi * w * a / e_star); }
  Real force(Real a) const { return 4 * e_star * a * a * a / (3 * R) - std::sqrt(8 * kPi * w * e_star * a * a * a); }
};

// Hertz slot + JKR slot at an overlap, with the neck standing (flag in/out); returns the total normal force along n.
Real total_force(const JkrRelations& j, Real delta, Real* flag, Real* energy = nullptr) {
  MaterialTable m;
  // E* of two like solids with nu = 0.25: E* = E / (2 (1 - nu^2)); G = E / (2 (1 + nu))
  const Real nu = 0.25, E = 2 * (1 - nu * nu) * j.e_star;
  m.add(material("p", E / (2 * (1 + nu)), nu, 1000));
  InteractionTable t(1);
  t.set(0, 0, "restitution", 1.0);
  t.set(0, 0, "work_of_adhesion", j.w);
  ContactIn c{};
  c.n = Vec3(0, 0, 1);
  c.v_rel = c.omega_i = c.omega_j = Vec3::Zero();
  c.overlap = delta;
  c.r_i = j.R;
  c.r_eff = j.R;
  c.wall = true;
  c.m_eff = 1;
  ContactOut o{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0};
  if (delta > 0) kernels::HertzNormal{}.eval(c, o, nullptr, kernels::HertzNormal{}.mix(m, t, 0, 0), StepContext{});
  const auto p = kernels::CohesionJkr{}.mix(m, t, 0, 0);
  REQUIRE(p.e_star == Approx(j.e_star).epsilon(1e-12));
  kernels::CohesionJkr{}.eval(c, o, flag, p, StepContext{});
  if (energy) *energy = o.energy;
  return o.force.z();
}

}  // namespace test_jkr_cases

using namespace test_jkr_cases;

TEST_CASE("cohesion/jkr: the JKR force of the contact radius, zero load, snap-in, pull-off and break",
          "[engine][cohesion][jkr][verification]") {
  const JkrRelations j{0.05, 1e8, 1e-3};  // w J/m^2, E* Pa, R m
  const Real f_c = kPi * j.w * j.R;
  const Real a_min = std::cbrt(kPi * j.w * j.R * j.R / (8 * j.e_star));
  SECTION("F(delta(a)) = F_JKR(a) from the break radius to well into compression") {
    for (Real s : {1.001, 1.2, 2.0, 3.0, 5.0, 10.0, 30.0}) {
      const Real a = s * a_min;
      Real flag = 1;
      INFO("a / a_min " << s << ", delta " << j.delta(a));
      CHECK(total_force(j, j.delta(a), &flag) == Approx(j.force(a)).epsilon(1e-9).margin(1e-12 * f_c));
      CHECK(flag == 1.0);
    }
  }
  SECTION("zero load at a0^3 = 9 pi w R^2 / (2 E*); at first touch -(4/3) pi w R") {
    const Real a0 = std::cbrt(9 * kPi * j.w * j.R * j.R / (2 * j.e_star));
    Real flag = 1;
    CHECK(std::abs(total_force(j, j.delta(a0), &flag)) < 1e-9 * f_c);
    flag = 0;
    CHECK(total_force(j, 1e-15 * j.R, &flag) == Approx(-4.0 / 3.0 * f_c).epsilon(1e-6));
    CHECK(flag == 1.0);
  }
  SECTION("the largest pull along the bonded branch is (3/2) pi w R; the neck breaks at delta_c pulling (5/6) pi w R") {
    const Real delta_c = -0.75 * std::cbrt(kPi * kPi * j.w * j.w * j.R / (j.e_star * j.e_star));
    Real least = 0;
    for (int k = 0; k <= 20000; ++k) {
      const Real delta = delta_c * (1 - 1e-9) + (0.5 * std::abs(delta_c) - delta_c) * k / 20000.0;
      Real flag = 1;
      least = std::min(least, total_force(j, delta, &flag));
    }
    CHECK(least == Approx(-1.5 * f_c).epsilon(1e-6));
    Real flag = 1;
    CHECK(total_force(j, delta_c * (1 - 1e-9), &flag) == Approx(-5.0 / 6.0 * f_c).epsilon(1e-3));
    CHECK(flag == 1.0);
    CHECK(total_force(j, delta_c * (1 + 1e-6), &flag) == 0.0);
    CHECK(flag == 0.0);  // broken: stays so across the gap
    CHECK(total_force(j, 0.5 * delta_c, &flag) == 0.0);
    CHECK(kernels::CohesionJkr{}.reach(kernels::CohesionJkr::Pair{j.w, j.e_star}, j.R) == Approx(-delta_c).epsilon(1e-12));
  }
  SECTION("approaching spheres feel nothing before they touch") {
    Real flag = 0;
    CHECK(total_force(j, -1e-3 * a_min * a_min / j.R, &flag) == 0.0);
    CHECK(flag == 0.0);
  }
  SECTION("the stored energy of the two slots is the potential of the JKR force, zero at the break") {
    for (Real s : {1.3, 2.0, 4.0, 12.0}) {
      const Real delta = j.delta(s * a_min), h = 1e-6 * a_min * a_min / j.R;
      Real f1 = 1, f2 = 1, f3 = 1, up, um;
      total_force(j, delta + h, &f1, &up);
      total_force(j, delta - h, &f2, &um);
      // the two slots' energies together (Hertz's own plus this slot's U_JKR - U_Hertz)
      INFO("a / a_min " << s);
      CHECK((up - um) / (2 * h) == Approx(total_force(j, delta, &f3)).epsilon(1e-5));
    }
    Real flag = 1, u;
    total_force(j, j.delta(a_min * (1 + 1e-7)), &flag, &u);
    CHECK(std::abs(u) < 1e-9 * f_c * a_min * a_min / j.R);
  }
}

namespace test_jkr_cases {

// A sphere of radius R below a ceiling (plane z = 0, normal -z), at first touch, at rest; w chosen so that the
// pull-off force (3/2) pi w R is `ratio` times its weight. Hertz slot with restitution e (its damping).
struct JkrHanging {
  Real R = 2e-3, G = 1e7, nu = 0.3, rho = 1000;
  Real m = 0, weight = 0, e_star = 0, w = 0;
  std::unique_ptr<Simulation> sim;

  JkrHanging(Real ratio, Real e) {
    m = rho * 4.0 / 3.0 * kPi * R * R * R;
    weight = m * 9.81;
    e_star = 2 * G * (1 + nu) / (2 * (1 - nu * nu));
    w = ratio * weight / (1.5 * kPi * R);
    sim = sphere_below_ceiling<kernels::CohesionJkr>(R, G, nu, rho, e, "work_of_adhesion", w, 1e-12);
  }
  Real overlap() const { return R + sim->state().bodies.x[0].z(); }
};

}  // namespace test_jkr_cases

TEST_CASE("a sphere hangs from a ceiling when the JKR pull-off (3/2) pi w R exceeds its weight, and falls when not",
          "[engine][cohesion][jkr][verification]") {
  SECTION("pull-off 1.25 x weight: it hangs where F_JKR(a) = -m g on the stable branch") {
    JkrHanging h(1.25, 0.5);
    h.sim->steps(20000);
    const JkrRelations j{h.w, h.e_star, h.R};
    // the stable root: a above the pull-off radius a_po (a_po^3 = 9 pi w R^2 / (8 E*)), where F rises with a
    Real lo = std::cbrt(9 * kPi * h.w * h.R * h.R / (8 * h.e_star)), hi = 50 * lo;
    REQUIRE(j.force(lo) < -h.weight);
    REQUIRE(j.force(hi) > -h.weight);
    for (int k = 0; k < 200; ++k) (j.force(0.5 * (lo + hi)) < -h.weight ? lo : hi) = 0.5 * (lo + hi);
    const Real delta_eq = j.delta(0.5 * (lo + hi));
    INFO("overlap " << h.overlap() << " m, expected " << delta_eq << " m, speed " << h.sim->state().bodies.v[0].norm());
    CHECK(std::abs(h.sim->state().bodies.v[0].z()) < 1e-6);
    CHECK(h.overlap() == Approx(delta_eq).epsilon(1e-4));
  }
  SECTION("pull-off 0.8 x weight: it falls") {
    JkrHanging h(0.8, 0.5);
    h.sim->steps(6000);
    CHECK(h.overlap() < -1e-3);
    CHECK(h.sim->state().bodies.v[0].z() < -0.1);
  }
}
