// Euler and velocity-Verlet integration of rigid bodies (translation + rotation by angular momentum).
#include "granum/engine/integrators.hpp"

#include <cmath>

namespace granum {

namespace {

inline bool isotropic(const Vec3& I) { return I.x() == I.y() && I.y() == I.z(); }

// q <- exp(w dt) q (world-frame angular velocity: left multiplication).
// The half angle h = |w| dt / 2 of a DEM step is tiny (|w| dt ~ 1e-4): below h = 1e-2 sin(h)/|w| and cos(h) come
// from their Taylor series in h^2 (truncation error < h^8 / 362880 ~ 3e-22, i.e. exact to round-off), which needs
// neither a square root nor trigonometric calls. Larger angles take the closed form.
[[gnu::always_inline]] inline void advance(Quat& q, const Vec3& w, Real dt) {
  const Real w2 = w.squaredNorm();
  if (w2 > 0) {
    const Real h2 = 0.25 * w2 * dt * dt;
    Real s_over_w, c;  // sin(h) / |w|, cos(h)
    if (h2 < 1e-4) {
      s_over_w = 0.5 * dt * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0))));
      c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0 - h2 * (1.0 / 40320.0))));
    } else {
      const Real wn = std::sqrt(w2), h = 0.5 * wn * dt;
      s_over_w = std::sin(h) / wn;
      c = std::cos(h);
    }
    const Vec3 axis = w * s_over_w;
    const Quat dq(c, axis.x(), axis.y(), axis.z());
    q = dq * q;
  }
  // Renormalise. |q|^2 stays 1 to round-off (dq is unit), so one Newton step for 1/sqrt(|q|^2) is exact to
  // round-off (error 3/8 (|q|^2 - 1)^2 < 1e-20) and needs neither a square root nor a division.
  const Real n2 = q.squaredNorm();
  if (std::abs(n2 - 1.0) < 1e-10) q.coeffs() *= 1.5 - 0.5 * n2;
  else q.normalize();
}

// The per-body functions, inlined into the integrator loops (out-of-line calls serialised the bodies' independent
// dependency chains: ~12 % of a drum step); the exported functions below wrap them.
[[gnu::always_inline]] inline Vec3 omega_of(const Quat& q, const Vec3& I, const Vec3& L) {
  if (isotropic(I)) return L / I.x();
  const Mat3 R = q.toRotationMatrix();
  return R * (R.transpose() * L).cwiseQuotient(I);
}

[[gnu::always_inline]] inline Vec3 rotate(Quat& q, const Vec3& I, const Vec3& L, Real dt) {
  if (isotropic(I)) {
    const Vec3 w = L / I.x();
    advance(q, w, dt);
    return w;
  }
  // Midpoint rule: omega at the orientation half a step ahead, then the full step from q.
  const Vec3 w0 = omega_of(q, I, L);
  Quat qh = q;
  advance(qh, w0, 0.5 * dt);
  const Vec3 wh = omega_of(qh, I, L);
  advance(q, wh, dt);
  return omega_of(q, I, L);
}

}  // namespace

Vec3 body_omega(const Quat& q, const Vec3& inertia, const Vec3& L) { return omega_of(q, inertia, L); }

Vec3 body_angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& omega) {
  if (isotropic(inertia)) return omega * inertia.x();
  const Mat3 R = q.toRotationMatrix();
  return R * (R.transpose() * omega).cwiseProduct(inertia);
}

Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt) { return rotate(q, inertia, L, dt); }

void EulerIntegrator::pre_force(BodyArrays&, Real, std::size_t, std::size_t) const {}

void EulerIntegrator::post_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (dt / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * dt;
    b.omega[i] = rotate(b.q[i], b.inertia[i], b.L[i], dt);
  }
}

void VelocityVerletIntegrator::pre_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  const Real h = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * h;
    b.omega[i] = rotate(b.q[i], b.inertia[i], b.L[i], dt);
  }
}

void VelocityVerletIntegrator::post_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  const Real h = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (h / b.mass[i]);
    b.L[i] += b.torque[i] * h;
    b.omega[i] = omega_of(b.q[i], b.inertia[i], b.L[i]);
  }
}

}  // namespace granum
