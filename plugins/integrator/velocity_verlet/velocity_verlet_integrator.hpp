#pragma once
// Velocity Verlet (kick-drift-kick): half kick of v and L, drift, rotation (granum/kernels/rigid_rotation.hpp);
// forces at x(t + dt); second half kick. order() == 2: bodies move in pre_force.
#include "granum/api/integrator.hpp"

namespace granum {

class VelocityVerletIntegrator final : public Integrator {
 public:
  void pre_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  void post_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  int order() const override { return 2; }
};

}  // namespace granum
