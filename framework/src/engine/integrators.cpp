// Euler and velocity-Verlet integration of rigid bodies (translation + rotation by angular momentum).
#include "granum/engine/integrators.hpp"

#include <cmath>

namespace granum {

namespace {

inline bool isotropic(const Vec3& I) { return I.x() == I.y() && I.y() == I.z(); }

// q <- exp(w dt) q (world-frame angular velocity: left multiplication).
inline void advance(Quat& q, const Vec3& w, Real dt) {
  const Real a = w.norm() * dt;
  if (a > 0) {
    const Real h = 0.5 * a;
    const Vec3 axis = w * (std::sin(h) / (w.norm()));
    const Quat dq(std::cos(h), axis.x(), axis.y(), axis.z());
    q = dq * q;
  }
  q.normalize();
}

}  // namespace

Vec3 body_omega(const Quat& q, const Vec3& inertia, const Vec3& L) {
  if (isotropic(inertia)) return L / inertia.x();
  const Mat3 R = q.toRotationMatrix();
  return R * (R.transpose() * L).cwiseQuotient(inertia);
}

Vec3 body_angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& omega) {
  if (isotropic(inertia)) return omega * inertia.x();
  const Mat3 R = q.toRotationMatrix();
  return R * (R.transpose() * omega).cwiseProduct(inertia);
}

Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt) {
  if (isotropic(inertia)) {
    const Vec3 w = L / inertia.x();
    advance(q, w, dt);
    return w;
  }
  // Midpoint rule: omega at the orientation half a step ahead, then the full step from q.
  const Vec3 w0 = body_omega(q, inertia, L);
  Quat qh = q;
  advance(qh, w0, 0.5 * dt);
  const Vec3 wh = body_omega(qh, inertia, L);
  advance(q, wh, dt);
  return body_omega(q, inertia, L);
}

void EulerIntegrator::pre_force(BodyArrays&, Real) const {}

void EulerIntegrator::post_force(BodyArrays& b, Real dt) const {
  const std::size_t n = b.size();
#pragma omp parallel for schedule(static) if (n >= 2048)
  for (std::size_t i = 0; i < n; ++i) {
    b.v[i] += b.force[i] * (dt / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * dt;
    b.omega[i] = rotate_body(b.q[i], b.inertia[i], b.L[i], dt);
  }
}

void VelocityVerletIntegrator::pre_force(BodyArrays& b, Real dt) const {
  const std::size_t n = b.size();
  const Real h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n >= 2048)
  for (std::size_t i = 0; i < n; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * h;
    b.omega[i] = rotate_body(b.q[i], b.inertia[i], b.L[i], dt);
  }
}

void VelocityVerletIntegrator::post_force(BodyArrays& b, Real dt) const {
  const std::size_t n = b.size();
  const Real h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n >= 2048)
  for (std::size_t i = 0; i < n; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.L[i] += b.torque[i] * h;
    b.omega[i] = body_omega(b.q[i], b.inertia[i], b.L[i]);
  }
}

}  // namespace granum
