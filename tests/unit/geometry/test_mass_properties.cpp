// Union mass properties against closed forms (sphere, two-sphere lens) and the table of docs/physics.md §3.1.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <vector>

#include "granum/geometry/mass_properties.hpp"
#include "relative_error.hpp"

using namespace granum;

namespace {
using granum::test::rel;
}  // namespace

TEST_CASE("single sphere uses the exact closed form", "[mass]") {
  const std::vector<Vec3> c{Vec3(0.1, -0.2, 0.3)};
  const std::vector<Real> r{0.002};
  const Real rho = 1370;
  const MassProperties p = union_mass_properties(c, r, rho);
  const Real v = 4.0 / 3.0 * kPi * 8e-9;  // 4/3 π r³
  CHECK(p.exact);
  CHECK(rel(p.volume, v) < 1e-12);
  CHECK(rel(p.mass, rho * v) < 1e-12);
  CHECK((p.com - c[0]).norm() < 1e-15);
  const Real i0 = 0.4 * rho * v * 4e-6;  // 2/5 m r²
  for (int d = 0; d < 3; ++d) CHECK(rel(p.principal_moments[d], i0) < 1e-9);
  CHECK(std::abs(p.inertia(0, 1)) < 1e-9 * i0);
  CHECK(p.principal_axes.determinant() == Approx(1.0));
}

TEST_CASE("non-overlapping spheres: exact sum with parallel axes", "[mass]") {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(0.003, 0, 0)};
  const std::vector<Real> r{0.001, 0.001};
  const MassProperties p = union_mass_properties(c, r, 1000);
  const Real m1 = 1000 * 4.0 / 3.0 * kPi * 1e-9;
  CHECK(p.exact);
  CHECK(p.com.x() == Approx(0.0015));
  // About the x axis (through both centres): 2 × 2/5 m r²; transverse: + 2 m (1.5 mm)².
  CHECK(rel(p.principal_moments[0], 2 * 0.4 * m1 * 1e-6) < 1e-9);
  CHECK(rel(p.principal_moments[2], 2 * 0.4 * m1 * 1e-6 + 2 * m1 * 2.25e-6) < 1e-9);
}

// Two equal spheres (radius r, centres ±d/2 on z) overlap in a lens = two spherical caps of height h = r − d/2.
// With a sphere's local coordinate ζ along z (centre at ζ = 0), the cap of sphere A inside B is ζ ∈ [d/2, r], of
// cross-section radius² ρ² = r² − ζ². Closed forms used as the reference (disc integrals of the cap):
//   V_cap  = π ∫ (r² − ζ²) dζ                      = π h² (3r − h)/3
//   Ixx+yy = ∫ρ² dV over the cap = (π/2) ∫ (r² − ζ²)² dζ  (axial moment of the cap / ρ_density)
//   ∫z² dV about the lens centre = π ∫ (r² − ζ²)(ζ − d/2)² dζ
// union = sphere A + sphere B − lens; the lens is symmetric about the mid-plane (two identical caps).
TEST_CASE("two overlapping equal spheres match the lens-corrected closed form", "[mass]") {
  const Real r = 1e-3, d = 1.2e-3, rho = 1000;
  const Real c = d / 2;
  // Antiderivatives of the polynomials above.
  auto F0 = [&](Real z) { return r * r * z - z * z * z / 3; };
  auto F2 = [&](Real z) { return r * r * r * r * z - 2 * r * r * z * z * z / 3 + std::pow(z, 5) / 5; };
  auto Fz = [&](Real z) {
    return r * r * z * z * z / 3 - c * r * r * z * z + c * c * r * r * z - std::pow(z, 5) / 5 + c * std::pow(z, 4) / 2 -
           c * c * z * z * z / 3;
  };
  const Real v_cap = kPi * (F0(r) - F0(c));
  const Real h = r - c;
  REQUIRE(v_cap == Approx(kPi * h * h * (3 * r - h) / 3).epsilon(1e-12));
  const Real v_lens = 2 * v_cap;
  const Real lens_axial = 2 * (kPi / 2) * (F2(r) - F2(c));   // ∫(x²+y²) over the lens
  const Real lens_zz = 2 * kPi * (Fz(r) - Fz(c));              // ∫z² over the lens (z from the lens centre)
  const Real lens_xx = lens_axial / 2;                         // ∫x² = ∫y² by symmetry
  const Real vs = 4.0 / 3.0 * kPi * r * r * r;
  const Real v_union = 2 * vs - v_lens;
  // Per unit density: sphere ∫x² = vs r²/5 about its centre; ∫z² gets + vs c² (parallel axis).
  const Real axial = rho * (2 * (2 * vs * r * r / 5) - lens_axial);
  const Real trans = rho * (2 * (vs * r * r / 5 + vs * r * r / 5 + vs * c * c) - (lens_xx + lens_zz));

  const std::vector<Vec3> centres{Vec3(0, 0, -c), Vec3(0, 0, c)};
  const std::vector<Real> radii{r, r};
  const MassProperties p = union_mass_properties(centres, radii, rho);
  CHECK_FALSE(p.exact);
  INFO("V " << p.volume << " vs " << v_union << "; I " << p.principal_moments.transpose() << " vs " << axial << ", "
            << trans << "; stated error " << p.relative_error);
  CHECK(rel(p.volume, v_union) < 1e-3);  // brief: < 1 %; the column rule does much better
  CHECK(rel(p.principal_moments[0], axial) < 1e-3);
  CHECK(rel(p.principal_moments[1], trans) < 1e-3);
  CHECK(rel(p.principal_moments[2], trans) < 1e-3);
  CHECK(p.com.norm() < 1e-12);
  CHECK(std::abs(p.principal_axes(2, 0)) == Approx(1.0));  // smallest moment about the line of centres
  // The stated error must really bound the error.
  CHECK(rel(p.volume, v_union) <= p.relative_error + 1e-12);
  CHECK(p.relative_error < 1e-2);
  // The same body rotated and translated gives the same moments (the grid is not aligned with the body then).
  const Mat3 rot = Eigen::AngleAxis<Real>(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 t(0.05, -0.02, 0.01);
  const std::vector<Vec3> moved{rot * centres[0] + t, rot * centres[1] + t};
  const MassProperties q = union_mass_properties(moved, radii, rho);
  CHECK(rel(q.volume, v_union) < 2e-3);
  CHECK(rel(q.principal_moments[0], axial) < 3e-3);
  CHECK(rel(q.principal_moments[2], trans) < 3e-3);
  CHECK((q.com - t).norm() < 1e-9);
  CHECK(std::abs(q.principal_axes.col(0).dot(rot.col(2))) == Approx(1.0).epsilon(1e-6));
  CHECK(q.principal_axes.determinant() == Approx(1.0));
}

TEST_CASE("cache returns the same result and bad input throws", "[mass]") {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(0.001, 0, 0)};
  const std::vector<Real> r{0.001, 0.0008};
  const MassProperties a = union_mass_properties(c, r, 1200);
  const MassProperties b = union_mass_properties(c, r, 1200);
  CHECK(a.volume == b.volume);
  MassPropertiesOptions nocache;
  nocache.use_cache = false;
  CHECK(union_mass_properties(c, r, 1200, nocache).volume == a.volume);
  const std::vector<Real> bad{0.001, -1};
  CHECK_THROWS_AS(union_mass_properties(c, bad, 1200), std::invalid_argument);
  const std::vector<Real> one{0.001};
  CHECK_THROWS_AS(union_mass_properties(c, one, 1200), std::invalid_argument);
  CHECK_THROWS_AS(union_mass_properties(c, r, 0), std::invalid_argument);
}
