#include "granum/integrators/euler_integrator.hpp"

#include "granum/kernels/rigid_rotation.hpp"

namespace granum {

void EulerIntegrator::pre_force(BodyArrays&, Real, std::size_t, std::size_t) const {}

void EulerIntegrator::post_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (dt / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * dt;
  }
  rotate_range(b, dt, begin, end);
}

}  // namespace granum
