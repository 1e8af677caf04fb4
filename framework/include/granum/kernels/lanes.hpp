#pragma once
// Contact laws over SIMD lanes: kLanes contacts at once, one instruction per operation for all of them.
//
// Why: the scalar contact loop is bound by its square roots and divisions (six to eight per contact, each a long
// latency on one unit) and by the chain of dependent operations through them (sqrt(R* delta) -> S_n -> damping ->
// F_n -> friction cap -> ...), which out-of-order execution can barely overlap across contacts. The lane form
// issues one packed square root for kLanes contacts and runs their chains side by side.
//
// A law opts in with a member
//   void eval_lanes(const ContactLanes&, OutLanes&, Real* const* history, const Pair* const* pair,
//                   const StepContext&) const;
// (history[l] and pair[l] belong to lane l's contact) that does what its eval() does, branch-free: both sides of a
// condition are computed and the lanes pick with select(). Written with the SAME operations in the SAME order as
// eval(), it gives the same bits (IEEE square root, division and products are exactly rounded, packed or not);
// tests/unit/engine/test_kernel_lanes.cpp checks that against eval(). With FMA contraction (-march=native) the
// compiler may fuse differently in the two forms, so they agree to rounding only — each form is still
// deterministic, and BatchedContactModel runs every contact through the same form (a partial last block too).
//
// std::experimental::simd (libstdc++, Parallelism TS 2) maps the lanes onto the target's vectors: 2 x 2 doubles
// with the x86-64 baseline's SSE2, one AVX2 register, or half an AVX-512 one with -march=native.
#include <cstddef>
#include <experimental/simd>

#include "granum/api/contact_model.hpp"

namespace granum::kernels {

namespace stdx = std::experimental;

inline constexpr int kLanes = kContactBlock;  // one block of a ContactBatch
using LReal = stdx::fixed_size_simd<Real, kLanes>;
using LMask = LReal::mask_type;

// The products and sums in Eigen's evaluation order for 3-vectors, so lane results match eval()'s bit for bit:
// dot and squared norm are (x x' + y y') + z z', the cross product is Eigen's cross().
struct LVec3 {
  LReal x, y, z;

  LReal dot(const LVec3& b) const { return x * b.x + y * b.y + z * b.z; }
  LReal squared_norm() const { return x * x + y * y + z * z; }
  LVec3 cross(const LVec3& b) const { return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x}; }
};

inline LVec3 operator+(const LVec3& a, const LVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LVec3 operator-(const LVec3& a, const LVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LVec3 operator*(const LReal& s, const LVec3& v) { return {s * v.x, s * v.y, s * v.z}; }
inline LVec3 operator*(const LVec3& v, const LReal& s) { return {v.x * s, v.y * s, v.z * s}; }
inline LVec3& operator+=(LVec3& a, const LVec3& b) { return a = a + b; }
inline LVec3& operator-=(LVec3& a, const LVec3& b) { return a = a - b; }

// m ? a : b, lane by lane.
inline LReal select(const LMask& m, const LReal& a, const LReal& b) {
  LReal r = b;
  stdx::where(m, r) = a;
  return r;
}
inline LVec3 select(const LMask& m, const LVec3& a, const LVec3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// One value per lane from f(lane).
template <class F>
LReal gather(F&& f) {
  return LReal([&](auto l) { return f(static_cast<int>(l)); });
}

// A mixed pair parameter of each lane's contact.
template <class P>
LReal pair_field(const P* const* p, Real P::*field) {
  return gather([&](int l) { return p[l]->*field; });
}

// Three history doubles per contact at history[l] + offset, in and out.
inline LVec3 load_history3(Real* const* h, int offset) {
  return {gather([&](int l) { return h[l][offset]; }), gather([&](int l) { return h[l][offset + 1]; }),
          gather([&](int l) { return h[l][offset + 2]; })};
}
inline void store_history3(Real* const* h, int offset, const LVec3& v) {
  for (int l = 0; l < kLanes; ++l) {
    h[l][offset] = v.x[l];
    h[l][offset + 1] = v.y[l];
    h[l][offset + 2] = v.z[l];
  }
}

// ContactIn / ContactOut of kLanes contacts as structure of arrays.
struct ContactLanes {
  LVec3 n;
  LReal overlap;
  LVec3 v_rel, omega_i, omega_j;
  LReal r_i, r_j, r_eff, m_eff, arm_i, arm_j;
  LMask wall;
};

struct OutLanes {
  LVec3 force, torque_i, torque_j;
  LReal fn, fn_elastic, energy;
};

// A block of the batch into lanes and back: one (unaligned) vector load or store per field.
inline LReal load(const Real (&a)[kLanes]) { return LReal(a, stdx::element_aligned); }
inline LVec3 load(const Real (&a)[3][kLanes]) { return {load(a[0]), load(a[1]), load(a[2])}; }
inline void store(const LReal& v, Real (&a)[kLanes]) { v.copy_to(a, stdx::element_aligned); }
inline void store(const LVec3& v, Real (&a)[3][kLanes]) {
  store(v.x, a[0]);
  store(v.y, a[1]);
  store(v.z, a[2]);
}

inline ContactLanes load_lanes(const ContactInBlock& b) {
  ContactLanes c;
  c.n = load(b.n);
  c.overlap = load(b.overlap);
  c.v_rel = load(b.v_rel);
  c.omega_i = load(b.omega_i);
  c.omega_j = load(b.omega_j);
  c.r_i = load(b.r_i);
  c.r_j = load(b.r_j);
  c.r_eff = load(b.r_eff);
  c.m_eff = load(b.m_eff);
  c.arm_i = load(b.arm_i);
  c.arm_j = load(b.arm_j);
  c.wall = load(b.wall) != Real(0);
  return c;
}

inline OutLanes load_lanes(const ContactOutBlock& b) {
  return OutLanes{load(b.force), load(b.torque_i), load(b.torque_j), load(b.fn), load(b.fn_elastic), load(b.energy)};
}

inline OutLanes zero_out_lanes() {
  const LReal z(0.0);
  return OutLanes{{z, z, z}, {z, z, z}, {z, z, z}, z, z, z};
}

inline void store_lanes(const OutLanes& o, ContactOutBlock& b) {
  store(o.force, b.force);
  store(o.torque_i, b.torque_i);
  store(o.torque_j, b.torque_j);
  store(o.fn, b.fn);
  store(o.fn_elastic, b.fn_elastic);
  store(o.energy, b.energy);
}

}  // namespace granum::kernels
