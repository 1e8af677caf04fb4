#pragma once
// Time integrators over batches of bodies (one virtual call per thread and step). Rotation integrates the angular
// momentum L in the world frame and recovers omega = R I^-1 R^T L from the principal moments (docs/physics.md §3.2), so
// gyroscopic terms of non-spherical clumps come out right.
//
// The engine runs a whole step in ONE OpenMP parallel region and calls pre_force / post_force from every thread of
// it with that thread's range [begin, end) of bodies (a fixed partition: the same thread then updates the sphere
// centres and sums the contact forces of the same bodies, with no barrier in between). An implementation updates
// the bodies of its range only and must not open a parallel region of its own.
// Where positions change: order() >= 2 moves bodies in pre_force only (forces at x(t + dt)); order() == 1 moves
// them in post_force only (forces at x(t)). The engine updates the sphere centres after that call alone.
#include <cstddef>

#include "granum/api/state.hpp"
#include "granum/export.hpp"

namespace granum {

class GRANUM_API Integrator {
 public:
  virtual ~Integrator();
  // Before forces are computed for this step (Verlet: half kick + drift; Euler: nothing), bodies [begin, end).
  virtual void pre_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const = 0;
  // After forces and torques are known (Verlet: second half kick; Euler: kick + drift), bodies [begin, end).
  virtual void post_force(BodyArrays& bodies, Real dt, std::size_t begin, std::size_t end) const = 0;
  // Order of accuracy: also says where positions change (above).
  virtual int order() const = 0;
};

}  // namespace granum
