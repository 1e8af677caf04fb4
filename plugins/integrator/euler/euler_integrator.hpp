#pragma once
// EDEM's first-order semi-implicit Euler: v += F/m dt, x += v dt, L += T dt, then the rotation at the new L
// (granum/kernels/rigid_rotation.hpp). Forces are evaluated at x(t) (order() == 1: bodies move in post_force).
#include "granum/api/integrator.hpp"

namespace granum {

class EulerIntegrator final : public Integrator {
 public:
  void pre_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  void post_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const override;
  int order() const override { return 1; }
};

}  // namespace granum
