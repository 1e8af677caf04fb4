#pragma once
// Time integrators over whole arrays (one virtual call per step). Rotation integrates the angular momentum L in the
// world frame and recovers omega = R I^-1 R^T L from the principal moments (PHYSICS.md §3.2), so gyroscopic terms
// of non-spherical clumps come out right.
#include "granum/api/state.hpp"
#include "granum/export.hpp"

namespace granum {

class GRANUM_API Integrator {
 public:
  virtual ~Integrator();
  // Before forces are computed for this step (Verlet: half kick + drift; Euler: nothing).
  virtual void pre_force(BodyArrays& bodies, Real dt) const = 0;
  // After forces and torques are known (Verlet: second half kick; Euler: kick + drift).
  virtual void post_force(BodyArrays& bodies, Real dt) const = 0;
  // Order of accuracy, for the log.
  virtual int order() const = 0;
};

}  // namespace granum
