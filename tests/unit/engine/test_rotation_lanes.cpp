// The integrators rotate groups of isotropic bodies (spheres) over SIMD lanes; every other body, and any group a
// lane of which leaves the common path (no spin, a large angle, a drifted norm), one by one. Reference: the one-body
// rotation rotate_body(), which test_friction_rolling checks against rigid-body dynamics. Same operations in the
// same order, so bit for bit without FMA; with FMA contraction (-march=native) the two forms may fuse differently.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "granum/integrators/euler_integrator.hpp"
#include "granum/integrators/velocity_verlet_integrator.hpp"
#include "granum/kernels/rigid_rotation.hpp"

using namespace granum;

namespace {

// Component c of a and b, vectors of norm `scale`: the same bits, or with FMA to rounding of the vector's norm.
bool same(Real a, Real b, Real scale) {
#if defined(__FMA__)
  return std::abs(a - b) <= 1e-13 * scale;
#else
  (void)scale;
  return std::memcmp(&a, &b, sizeof(Real)) == 0;
#endif
}

// n bodies: isotropic unless `clump(k)`; angular momentum from spin rates up to `max_spin` rad/s (some zero).
BodyArrays bodies(std::size_t n, std::mt19937_64& g, Real max_spin, bool (*clump)(std::size_t)) {
  std::uniform_real_distribution<Real> u(-1, 1);
  BodyArrays b;
  for (std::size_t k = 0; k < n; ++k) {
    const Real I = 1e-9 * (1 + 0.5 * (u(g) + 1));
    const Vec3 inertia = clump(k) ? Vec3(I, 1.7 * I, 2.3 * I) : Vec3::Constant(I);
    Quat q(u(g), u(g), u(g), u(g));
    q.normalize();
    // now and then a quaternion drifted from unit norm, as after many steps
    if (k % 11 == 3) q.coeffs() *= 1 + 3e-11;
    const Vec3 w = (k % 13 == 5) ? Vec3::Zero() : Vec3(max_spin * Vec3(u(g), u(g), u(g)));
    b.x.push_back(Vec3::Zero());
    b.v.push_back(Vec3::Zero());
    b.q.push_back(q);
    b.L.push_back(body_angular_momentum(q, inertia, w));
    b.omega.push_back(w);
    b.force.push_back(Vec3::Zero());
    b.torque.push_back(Vec3::Zero());
    b.mass.push_back(1e-4);
    b.inertia.push_back(inertia);
  }
  return b;
}

// The integrator's rotation (velocity Verlet: in pre_force; Euler: in post_force) of bodies [begin, end), with no
// torque, against rotate_body() body by body.
void check_against_one_by_one(const Integrator& integ, BodyArrays b, Real dt, std::size_t begin, std::size_t end) {
  BodyArrays ref = b;
  if (integ.order() >= 2) integ.pre_force(b, dt, begin, end);
  else integ.post_force(b, dt, begin, end);
  std::size_t rotated = 0;
  for (std::size_t k = 0; k < b.q.size(); ++k) {
    Quat q = ref.q[k];
    const Vec3 w = (k >= begin && k < end) ? rotate_body(q, ref.inertia[k], ref.L[k], dt) : ref.omega[k];
    if (k < begin || k >= end) q = ref.q[k];
    INFO("body " << k << " of [" << begin << ", " << end << "), inertia " << ref.inertia[k].transpose());
    for (int c = 0; c < 4; ++c) CHECK(same(b.q[k].coeffs()[c], q.coeffs()[c], 1.0));
    for (int c = 0; c < 3; ++c) CHECK(same(b.omega[k][c], w[c], w.norm()));
    if (!(b.q[k].coeffs() == ref.q[k].coeffs())) ++rotated;
  }
  CHECK(rotated > 0);
}

}  // namespace

TEST_CASE("spheres rotated over SIMD lanes match the one-body rotation bit for bit", "[engine][lanes]") {
  std::mt19937_64 g(11);
  const VelocityVerletIntegrator verlet;
  const EulerIntegrator euler;
  const auto none = [](std::size_t) { return false; };
  const auto some = [](std::size_t k) { return k % 17 == 9; };  // a clump now and then: its group runs one by one
  for (Real spin : {30.0, 3e3, 3e5}) {  // 3e5 rad/s: a half angle beyond the Taylor series at dt = 1e-6 s
    INFO("max spin " << spin << " rad/s");
    const BodyArrays a = bodies(203, g, spin, none), c = bodies(203, g, spin, some);
    check_against_one_by_one(verlet, a, 1e-6, 0, 203);
    check_against_one_by_one(verlet, a, 1e-6, 5, 150);  // groups that do not start at 0, a short tail
    check_against_one_by_one(verlet, c, 1e-6, 0, 203);
    check_against_one_by_one(euler, a, 1e-6, 0, 203);
  }
}
