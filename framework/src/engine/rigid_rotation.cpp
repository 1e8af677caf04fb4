// Rigid-body rotation by angular momentum (granum/kernels/rigid_rotation.hpp): the midpoint exponential map, body by
// body and over groups and SIMD lanes. The integrators that call it live in plugins/integrator/.
#include "granum/kernels/rigid_rotation.hpp"

#include <algorithm>
#include <cmath>

#include "granum/kernels/lanes.hpp"

namespace granum {

namespace {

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
// measurable (BM_ClumpEuler); the grouping in rotate_range is what pays (docs/performance.md).
[[gnu::always_inline]] inline Vec3 omega_from_inverse(const Quat& q, const Vec3& inv_I, const Vec3& L) {
  return q * (q.conjugate() * L).cwiseProduct(inv_I);
}

[[gnu::always_inline]] inline Vec3 rotate(Quat& q, const Vec3& I, const Vec3& L, Real dt) {
  if (isotropic_inertia(I)) {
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

// The rotation of kLanes consecutive isotropic bodies (spheres: most bodies of a sphere bed) at once: advance()
// with w = L / I over SIMD lanes, the same operations in the same order, so the same bits; the quaternion product
// in the order of Eigen's SSE2 kernel (Geometry_SIMD.h), which dq * q runs in the scalar form. Returns false,
// changing nothing, when a lane leaves the common path (no spin, a half angle beyond the Taylor series, a norm
// drifted beyond the Newton step): the caller then rotates the bodies one by one. The rotation took 9 % of a
// 1-thread sphere-drum step one by one, 4.8 % over lanes (perf).
bool rotate_isotropic_lanes(BodyArrays& b, Real dt, std::size_t g) {
  using kernels::LReal;
  namespace stdx = std::experimental;
  constexpr int W = kernels::kLanes;
  // lane l holds body g + l
  const auto lane = [&](auto f) { return kernels::gather([&](int l) { return f(g + static_cast<std::size_t>(l)); }); };
  const LReal I = lane([&](std::size_t k) { return b.inertia[k].x(); });
  const LReal wx = lane([&](std::size_t k) { return b.L[k].x(); }) / I;
  const LReal wy = lane([&](std::size_t k) { return b.L[k].y(); }) / I;
  const LReal wz = lane([&](std::size_t k) { return b.L[k].z(); }) / I;
  const LReal w2 = wx * wx + wy * wy + wz * wz;
  const LReal h2 = 0.25 * w2 * dt * dt;
  if (!stdx::all_of(w2 > 0) || !stdx::all_of(h2 < 1e-4)) return false;
  const LReal s_over_w = 0.5 * dt * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0))));
  const LReal c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0 - h2 * (1.0 / 40320.0))));
  const LReal ax = wx * s_over_w, ay = wy * s_over_w, az = wz * s_over_w, aw = c;  // dq
  const LReal bx = lane([&](std::size_t k) { return b.q[k].x(); }), by = lane([&](std::size_t k) { return b.q[k].y(); });
  const LReal bz = lane([&](std::size_t k) { return b.q[k].z(); }), bw = lane([&](std::size_t k) { return b.q[k].w(); });
  const LReal qx = (aw * bx + ay * bz) - (az * by - ax * bw);
  const LReal qy = (aw * by + ay * bw) + (az * bx - ax * bz);
  const LReal qz = (aw * bz - ay * bx) + (az * bw + ax * by);
  const LReal qw = (aw * bw - ay * by) - (az * bz + ax * bx);
  const LReal n2 = (qx * qx + qz * qz) + (qy * qy + qw * qw);  // Eigen's squaredNorm of 4 over two packets
  if (!stdx::all_of(stdx::abs(n2 - 1.0) < 1e-10)) return false;
  const LReal f = 1.5 - 0.5 * n2;
  for (int l = 0; l < W; ++l) {
    const std::size_t k = g + static_cast<std::size_t>(l);
    b.q[k].coeffs() << qx[l] * f[l], qy[l] * f[l], qz[l] * f[l], qw[l] * f[l];
    b.omega[k] = Vec3(wx[l], wy[l], wz[l]);
  }
  return true;
}

}  // namespace

Vec3 rotate_body(Quat& q, const Vec3& inertia, const Vec3& L, Real dt) { return rotate(q, inertia, L, dt); }

// rotate() for bodies [begin, end), in groups of kGroup bodies taken stage by stage (each stage of the midpoint
// rule for the whole group, then the next). One body's rotation is a chain of ~250 dependent operations, too long
// for the out-of-order window to overlap the next body's: body by body, the clumps' rotation ran at the chain's
// latency (BM_ClumpEuler). The operations on each body are exactly rotate()'s, so the result is the same bit for bit.
void rotate_range(BodyArrays& b, Real dt, std::size_t begin, std::size_t end) {
  constexpr std::size_t kGroup = 8;
  Vec3 inv_I[kGroup], w[kGroup];
  Quat qh[kGroup];
  bool iso[kGroup];
  constexpr std::size_t W = static_cast<std::size_t>(kernels::kLanes);
  for (std::size_t g = begin; g < end; g += kGroup) {
    const std::size_t n = std::min(kGroup, end - g);
    if (n == kGroup) {  // a whole group of isotropic bodies: over lanes, kLanes at a time
      bool all_iso = true;
      for (std::size_t k = 0; k < n; ++k) all_iso = all_iso && isotropic_inertia(b.inertia[g + k]);
      if (all_iso) {
        std::size_t done = 0;
        while (done < n && rotate_isotropic_lanes(b, dt, g + done)) done += W;
        for (std::size_t k = done; k < n; ++k) b.omega[g + k] = rotate(b.q[g + k], b.inertia[g + k], b.L[g + k], dt);
        continue;
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3& I = b.inertia[g + k];
      iso[k] = isotropic_inertia(I);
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


}  // namespace granum
