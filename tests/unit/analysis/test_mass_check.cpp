// Mass check on lattices of known solid fraction (simple cubic π/6, FCC π/(3√2)) and on cut single bodies.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "granum/analysis/mass_check.hpp"

using namespace granum;

TEST_CASE("simple cubic lattice in a vessel gives pi/6", "[mass_check]") {
  const Real r = 1e-3, a = 2 * r, rho = 1370;
  std::vector<Vec3> c;
  std::vector<Real> rr;
  const Vec3 off(0.37e-3, -0.21e-3, 0.13e-3);  // arbitrary phase between lattice and vessel
  for (int i = -23; i <= 23; ++i)
    for (int j = -23; j <= 23; ++j)
      for (int k = -2; k <= 23; ++k) {
        c.push_back(off + a * Vec3(i, j, k));
        rr.push_back(r);
      }
  CylindricalVessel v;
  v.inner_radius = 0.04;
  v.height = 0.04;
  const MassCheckResult m = mass_in_vessel(c, rr, rho, v);
  INFO("solid fraction " << m.solid_fraction << ", cut " << m.bodies_cut << ", inside " << m.bodies_inside);
  CHECK(m.solid_fraction == Approx(kPi / 6).epsilon(0.01));
  CHECK(m.bulk_density == Approx(rho * kPi / 6).epsilon(0.01));
  CHECK(m.vessel_volume == Approx(kPi * 0.04 * 0.04 * 0.04));
  CHECK(m.bodies_cut > 0);
  CHECK_FALSE(m.relative_error);
}

TEST_CASE("FCC lattice in a tilted vessel gives pi/(3 sqrt 2)", "[mass_check]") {
  const Real r = 1e-3, a = 2 * std::sqrt(2.0) * r;  // touching along the face diagonals
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  std::vector<Vec3> c;
  std::vector<Real> rr;
  for (int i = -15; i <= 15; ++i)
    for (int j = -15; j <= 15; ++j)
      for (int k = -15; k <= 15; ++k)
        for (const Vec3& b : basis) {
          c.push_back(a * (Vec3(i, j, k) + b) + Vec3(0.11e-3, 0.07e-3, -0.05e-3));
          rr.push_back(r);
        }
  CylindricalVessel v;
  v.axis = Vec3(1, 1, 1).normalized();
  v.base_centre = -0.012 * v.axis;
  v.inner_radius = 0.02;
  v.height = 0.024;
  MassCheckOptions opt;
  opt.measured_mass = 1.0;
  const MassCheckResult m = mass_in_vessel(c, rr, 1000, v, opt);
  INFO("solid fraction " << m.solid_fraction << " vs " << kPi / (3 * std::sqrt(2.0)));
  CHECK(m.solid_fraction == Approx(kPi / (3 * std::sqrt(2.0))).epsilon(0.01));
  REQUIRE(m.relative_error);
  CHECK(*m.relative_error == Approx(m.mass - 1.0));
}

TEST_CASE("cut bodies count the part inside", "[mass_check]") {
  CylindricalVessel v;
  v.inner_radius = 0.0475;  // the paper's vessel
  v.height = 0.045;
  const std::vector<Real> r1{1e-3};
  // Sphere centred on the bottom plane: half inside.
  const std::vector<Vec3> on_base{Vec3(0.01, 0, 0)};
  CHECK(union_fraction_inside(on_base, r1, v) == Approx(0.5).margin(2e-3));
  // Sphere centred on the wall: the wall bends away from its tangent plane by y²/(2R), which removes
  // ∫∫ y²/(2R) dA = π r⁴/(8R) over the sphere's cross-section disc: fraction = 1/2 − 3r/(32R) (to first order in r/R).
  const std::vector<Vec3> on_wall{Vec3(0.0475, 0, 0.02)};
  CHECK(union_fraction_inside(on_wall, r1, v) == Approx(0.5 - 3 * 1e-3 / (32 * 0.0475)).margin(2e-4));
  // A two-sphere clump fully inside counts its full mass, exactly.
  const std::vector<Vec3> c{Vec3(0, 0, 0.01), Vec3(1e-3, 0, 0.01), Vec3(0.0475, 0, 0.02)};
  const std::vector<Real> rr{1e-3, 1e-3, 1e-3};
  const std::vector<Index> body{0, 0, 1};
  const std::vector<Real> mass{5e-5, 2e-5}, vol{4e-8, 1.5e-8};
  const MassCheckResult m = mass_in_vessel_clumps(c, rr, body, mass, vol, v);
  CHECK(m.bodies_inside == 1);
  CHECK(m.bodies_cut == 1);
  CHECK(m.mass == Approx(5e-5 + (0.5 - 3 * 1e-3 / (32 * 0.0475)) * 2e-5).margin(1e-8));
  const std::vector<Index> bad{0, 0, 5};
  CHECK_THROWS_AS(mass_in_vessel_clumps(c, rr, bad, mass, vol, v), std::invalid_argument);
}
