// cohesion/sjkr (docs/physics.md §10). References: the intersection circle of two spheres from plane geometry
// (independent of the law's closed form), the force as minus the derivative of the stored cohesive potential, and
// the pull-off force of a Hertz + SJKR contact on a plane, F_po = (2/3) pi^3 R^2 k_c^3 / E*^2 (maximum over the
// overlap of k_c 2 pi R delta - (4/3) E* sqrt(R) delta^(3/2)): a sphere hangs from a cohesive ceiling when F_po
// exceeds its weight and drops when it does not, and where it hangs the forces balance.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine_test_helpers.hpp"
#include "granum/engine/composite_contact_model.hpp"
#include "granum/laws/sjkr.hpp"

using namespace granum;
using namespace granum::test;

namespace {

kernels::CohesionSjkr::Pair pair(Real k_c) { return kernels::CohesionSjkr::Pair{k_c}; }

ContactOut eval(const ContactIn& c, Real k_c) {
  ContactOut o{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0};
  kernels::CohesionSjkr{}.eval(c, o, nullptr, pair(k_c), StepContext{});
  return o;
}

ContactIn contact(Real ri, Real rj, bool wall, Real delta) {
  ContactIn c{};
  c.n = Vec3(0, 0, 1);
  c.overlap = delta;
  c.r_i = ri;
  c.r_j = rj;
  c.wall = wall;
  return c;
}

}  // namespace

TEST_CASE("cohesion/sjkr pulls with k_c times the area of the spheres' intersection circle", "[engine][cohesion]") {
  const Real k_c = 3e4, ri = 2e-3, rj = 3e-3;
  for (Real delta : {1e-7, 1e-5, 2e-4}) {
    // The circle where the spheres' surfaces meet lies at x from i's centre, x = (d^2 + ri^2 - rj^2) / (2 d).
    const Real d = ri + rj - delta, x = (d * d + ri * ri - rj * rj) / (2 * d);
    const Real area = kPi * (ri * ri - x * x);
    const ContactOut o = eval(contact(ri, rj, false, delta), k_c);
    INFO("delta " << delta);
    CHECK(o.force.z() == Approx(-k_c * area).epsilon(1e-10));  // attractive: along -n on i
    CHECK(o.force.x() == 0.0);
    // A wall: the circle of a sphere cut by a plane at depth delta.
    const Real wall_area = kPi * (ri * ri - (ri - delta) * (ri - delta));
    CHECK(eval(contact(ri, 0, true, delta), k_c).force.z() == Approx(-k_c * wall_area).epsilon(1e-10));
    // The stored energy is the potential of the force: F = -dU/d(delta) (central difference).
    const Real h = delta * 1e-3;
    const Real dU = eval(contact(ri, rj, false, delta + h), k_c).energy - eval(contact(ri, rj, false, delta - h), k_c).energy;
    CHECK(-dU / (2 * h) == Approx(-o.force.z()).epsilon(1e-5));
  }
  CHECK(eval(contact(ri, rj, false, 1e-5), 0).force.norm() == 0.0);
}

namespace {

// A sphere of radius R below a ceiling (plane z = 0, normal -z) of its own material, starting at rest at the
// overlap of the largest pull, with k_c chosen so that the pull-off force is `ratio` times its weight.
struct Hanging {
  Real R = 2e-3, G = 1e7, nu = 0.3, rho = 1000, e = 0.5;
  Real m = 0, weight = 0, e_star = 0, k_c = 0, delta_star = 0;
  std::unique_ptr<Simulation> sim;

  Hanging(Real ratio, Real restitution) : e(restitution) {
    m = rho * 4.0 / 3.0 * kPi * R * R * R;
    weight = m * 9.81;
    const Real E = 2 * G * (1 + nu);
    e_star = E / (2 * (1 - nu * nu));
    k_c = std::cbrt(3 * ratio * weight * e_star * e_star / (2 * kPi * kPi * kPi * R * R));
    delta_star = std::pow(kPi * k_c * std::sqrt(R) / e_star, 2);
    sim = sphere_below_ceiling<kernels::CohesionSjkr>(R, G, nu, rho, e, "cohesion_energy_density", k_c, delta_star);
  }
  Real overlap() const { return R + sim->state().bodies.x[0].z(); }
  // Net upward force at an overlap: the exact SJKR attraction minus the Hertz push minus the weight.
  Real net_up(Real delta) const {
    return k_c * kPi * (2 * R * delta - delta * delta) - 4.0 / 3.0 * e_star * std::sqrt(R) * std::pow(delta, 1.5) - weight;
  }
};

}  // namespace

TEST_CASE("a sphere hangs from a cohesive ceiling when the SJKR pull-off force exceeds its weight, and drops when not",
          "[engine][cohesion][verification]") {
  SECTION("pull-off 1.25 x weight: it stays, and settles where the forces balance") {
    Hanging h(1.25, 0.5);
    h.sim->steps(8000);  // about 0.1 s: some 100 periods of the contact's oscillation, damped by e = 0.5
    const Real delta = h.overlap();
    INFO("overlap " << delta << " m, delta* " << h.delta_star << " m, speed " << h.sim->state().bodies.v[0].norm());
    REQUIRE(delta > h.delta_star);  // on the stable side of the peak
    CHECK(std::abs(h.sim->state().bodies.v[0].z()) < 1e-6);
    // The stable root of net_up: bisect on [delta*, 10 delta*] (net_up > 0 at delta*, < 0 far in).
    Real lo = h.delta_star, hi = 10 * h.delta_star;
    REQUIRE(h.net_up(lo) > 0);
    REQUIRE(h.net_up(hi) < 0);
    for (int k = 0; k < 200; ++k) (h.net_up(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    CHECK(delta == Approx(0.5 * (lo + hi)).epsilon(1e-4));
  }
  SECTION("pull-off 0.8 x weight: it falls off") {
    Hanging h(0.8, 0.5);
    h.sim->steps(4000);
    CHECK(h.overlap() < -1e-3);  // a millimetre below the ceiling and falling
    CHECK(h.sim->state().bodies.v[0].z() < -0.1);
  }
  SECTION("no damping (e = 1): kinetic + elastic + cohesive + gravitational energy is conserved while it oscillates") {
    Hanging h(1.25, 1.0);
    const auto total = [&] { return h.sim->energies().mechanical() + h.weight * h.sim->state().bodies.x[0].z(); };
    h.sim->step();
    const Real e0 = total();
    Real worst = 0, swing = 0;
    for (int k = 0; k < 3000; ++k) {
      h.sim->step();
      worst = std::max(worst, std::abs(total() - e0));
      swing = std::max(swing, h.sim->energies().total());
    }
    INFO("largest kinetic energy " << swing << " J, worst energy error " << worst << " J");
    REQUIRE(swing > 0);
    CHECK(h.overlap() > 0);
    CHECK(worst < 2e-3 * swing);
  }
}
