#pragma once
// Time integrators (engine classes; plugins integrator/euler and integrator/velocity_verlet register them).
// Translation: Euler (EDEM's first-order, semi-implicit: v += F/m dt, x += v dt) or velocity Verlet (kick-drift-
// kick). Rotation: the angular momentum L is integrated in the world frame (L += T dt), omega = R diag(1/I) R^T L,
// and the quaternion advances by the exponential map with omega re-evaluated at the half-step orientation (second
// order, like LIGGGHTS' Richardson step), renormalised every step. Spheres with isotropic inertia take a fast path.
// The engine evaluates forces after pre_force: Euler's force is at x(t), Verlet's at x(t + dt) (order() == 2).
#include "granum/api/integrator.hpp"
#include "granum/export.hpp"

namespace granum {

// omega from L for a body with orientation q and principal moments I.
GRANUM_API Vec3 body_omega(const Quat& q, const Vec3& inertia, const Vec3& L);
// Angular momentum of a body spinning at omega (world).
GRANUM_API Vec3 body_angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& omega);
// Advances q by dt at constant L (midpoint exponential map) and returns omega at the new orientation.
GRANUM_API Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt);

class GRANUM_API EulerIntegrator final : public Integrator {
 public:
  void pre_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  void post_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  int order() const override { return 1; }
};

class GRANUM_API VelocityVerletIntegrator final : public Integrator {
 public:
  void pre_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  void post_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  int order() const override { return 2; }
};

}  // namespace granum
