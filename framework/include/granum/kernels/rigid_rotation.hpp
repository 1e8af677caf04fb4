#pragma once
// Rigid-body rotation for integrators (SDK): the angular momentum L is integrated in the world frame by the
// integrator (L += T dt), omega = R diag(1/I) R^T L, and the quaternion advances by the exponential map with omega
// re-evaluated at the half-step orientation (second order, like LIGGGHTS' Richardson step), renormalised every step.
// Spheres (isotropic inertia) take a fast path. docs/physics.md §3.2.
// The integrators of plugins/integrator/* do the translation and the kick of L themselves and call rotate_range()
// once per range of bodies; the engine uses body_omega / body_angular_momentum when it sets a body's spin.
#include <cstddef>

#include "granum/api/state.hpp"
#include "granum/export.hpp"

namespace granum {

inline bool isotropic_inertia(const Vec3& I) { return I.x() == I.y() && I.y() == I.z(); }

// omega from L for a body with orientation q and principal moments I (inline: the integrators call it per body).
inline Vec3 body_omega(const Quat& q, const Vec3& inertia, const Vec3& L) {
  if (isotropic_inertia(inertia)) return L / inertia.x();
  return q * (q.conjugate() * L).cwiseProduct(inertia.cwiseInverse());
}
// Angular momentum of a body spinning at omega (world).
inline Vec3 body_angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& omega) {
  if (isotropic_inertia(inertia)) return omega * inertia.x();
  return q * (q.conjugate() * omega).cwiseProduct(inertia);
}
// Advances q by dt at constant L (midpoint exponential map) and returns omega at the new orientation.
GRANUM_API Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt);
// rotate_body() for bodies [begin, end) of b at their current L: b.q and b.omega updated, the same bits as body by
// body (grouped and over SIMD lanes for speed).
GRANUM_API void rotate_range(BodyArrays& b, Real dt, std::size_t begin, std::size_t end);

}  // namespace granum
