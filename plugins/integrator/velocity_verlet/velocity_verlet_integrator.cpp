#include "granum/integrators/velocity_verlet_integrator.hpp"

#include "granum/kernels/rigid_rotation.hpp"

namespace granum {

void VelocityVerletIntegrator::pre_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  const Real h = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * h;
  }
  rotate_range(b, dt, begin, end);
}

void VelocityVerletIntegrator::post_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  const Real h = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.L[i] += b.torque[i] * h;
    b.omega[i] = body_omega(b.q[i], b.inertia[i], b.L[i]);
  }
}

}  // namespace granum
