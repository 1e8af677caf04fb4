// Euler and velocity-Verlet integration of rigid bodies (translation + rotation by angular momentum).
#include "granum/engine/integrators.hpp"

#include <algorithm>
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
// omega = R diag(1/I) R^T L with the two rotations done on the quaternion (q^-1 L q, then back), the inverse
// moments computed once per body and step instead of three divisions per call. On its own this changed nothing
// measurable (BM_ClumpEuler); the grouping in rotate_range is what pays (docs/performance.md, session 6).
[[gnu::always_inline]] inline Vec3 omega_from_inverse(const Quat& q, const Vec3& inv_I, const Vec3& L) {
  return q * (q.conjugate() * L).cwiseProduct(inv_I);
}

[[gnu::always_inline]] inline Vec3 omega_of(const Quat& q, const Vec3& I, const Vec3& L) {
  if (isotropic(I)) return L / I.x();
  return omega_from_inverse(q, I.cwiseInverse(), L);
}

[[gnu::always_inline]] inline Vec3 rotate(Quat& q, const Vec3& I, const Vec3& L, Real dt) {
  if (isotropic(I)) {
    const Vec3 w = L / I.x();
    advance(q, w, dt);
    return w;
  }
  // Midpoint rule: omega at the orientation half a step ahead, then the full step from q.
  const Vec3 inv_I = I.cwiseInverse();
  const Vec3 w0 = omega_from_inverse(q, inv_I, L);
  Quat qh = q;
  advance(qh, w0, 0.5 * dt);
  const Vec3 wh = omega_from_inverse(qh, inv_I, L);
  advance(q, wh, dt);
  return omega_from_inverse(q, inv_I, L);
}

// rotate() for bodies [begin, end), in groups of kGroup bodies taken stage by stage (each stage of the midpoint
// rule for the whole group, then the next). One body's rotation is a chain of ~250 dependent operations, too long
// for the out-of-order window to overlap the next body's: body by body, the clumps' rotation ran at the chain's
// latency (BM_ClumpEuler). The operations on each body are exactly rotate()'s, so the result is the same bit for bit.
void rotate_range(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) {
  constexpr std::size_t kGroup = 8;
  Vec3 inv_I[kGroup], w[kGroup];
  Quat qh[kGroup];
  bool iso[kGroup];
  for (std::size_t g = begin; g < end; g += kGroup) {
    const std::size_t n = std::min(kGroup, end - g);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3& I = b.inertia[g + k];
      iso[k] = isotropic(I);
      if (iso[k]) {
        w[k] = b.L[g + k] / I.x();
      } else {
        inv_I[k] = I.cwiseInverse();
        w[k] = omega_from_inverse(b.q[g + k], inv_I[k], b.L[g + k]);
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (iso[k]) continue;
      qh[k] = b.q[g + k];
      advance(qh[k], w[k], 0.5 * dt);
    }
    for (std::size_t k = 0; k < n; ++k)
      if (!iso[k]) w[k] = omega_from_inverse(qh[k], inv_I[k], b.L[g + k]);
    for (std::size_t k = 0; k < n; ++k) advance(b.q[g + k], w[k], dt);
    for (std::size_t k = 0; k < n; ++k)
      b.omega[g + k] = iso[k] ? w[k] : omega_from_inverse(b.q[g + k], inv_I[k], b.L[g + k]);
  }
}

}  // namespace

Vec3 body_omega(const Quat& q, const Vec3& inertia, const Vec3& L) { return omega_of(q, inertia, L); }

Vec3 body_angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& omega) {
  if (isotropic(inertia)) return omega * inertia.x();
  return q * (q.conjugate() * omega).cwiseProduct(inertia);
}

Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt) { return rotate(q, inertia, L, dt); }

void EulerIntegrator::pre_force(BodyArrays&, Real, std::size_t, std::size_t) const {}

void EulerIntegrator::post_force(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i) {
    b.v[i] += b.force[i] * (dt / b.mass[i]);
    b.x[i] += b.v[i] * dt;
    b.L[i] += b.torque[i] * dt;
  }
  rotate_range(b, dt, begin, end);
}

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
    b.omega[i] = omega_of(b.q[i], b.inertia[i], b.L[i]);
  }
}

}  // namespace granum
