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
// deterministic, and BatchedContactModel runs every contact through the same form (the last partial block is padded).
//
// std::experimental::simd (libstdc++, Parallelism TS 2) maps the lanes onto the target's vectors: 2 x 2 doubles
// with the x86-64 baseline's SSE2, one AVX2 register, or half an AVX-512 one with -march=native.
#include <array>
#include <cstddef>
#include <experimental/simd>

#include "granum/api/contact_model.hpp"

namespace granum::kernels {

namespace stdx = std::experimental;

inline constexpr int kLanes = 4;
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
template <class F>
LVec3 gather3(F&& f) {
  return {gather([&](int l) { return f(l).x(); }), gather([&](int l) { return f(l).y(); }),
          gather([&](int l) { return f(l).z(); })};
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

// Lane l holds contact idx[l].
inline ContactLanes load_lanes(const ContactIn* in, const std::array<std::size_t, kLanes>& idx) {
  const auto at = [&](int l) -> const ContactIn& { return in[idx[static_cast<std::size_t>(l)]]; };
  ContactLanes c;
  c.n = gather3([&](int l) { return at(l).n; });
  c.overlap = gather([&](int l) { return at(l).overlap; });
  c.v_rel = gather3([&](int l) { return at(l).v_rel; });
  c.omega_i = gather3([&](int l) { return at(l).omega_i; });
  c.omega_j = gather3([&](int l) { return at(l).omega_j; });
  c.r_i = gather([&](int l) { return at(l).r_i; });
  c.r_j = gather([&](int l) { return at(l).r_j; });
  c.r_eff = gather([&](int l) { return at(l).r_eff; });
  c.m_eff = gather([&](int l) { return at(l).m_eff; });
  c.arm_i = gather([&](int l) { return at(l).arm_i; });
  c.arm_j = gather([&](int l) { return at(l).arm_j; });
  c.wall = gather([&](int l) { return at(l).wall ? Real(1) : Real(0); }) != Real(0);
  return c;
}

inline OutLanes load_lanes(const ContactOut* out, const std::array<std::size_t, kLanes>& idx) {
  const auto at = [&](int l) -> const ContactOut& { return out[idx[static_cast<std::size_t>(l)]]; };
  OutLanes o;
  o.force = gather3([&](int l) { return at(l).force; });
  o.torque_i = gather3([&](int l) { return at(l).torque_i; });
  o.torque_j = gather3([&](int l) { return at(l).torque_j; });
  o.fn = gather([&](int l) { return at(l).fn; });
  o.fn_elastic = gather([&](int l) { return at(l).fn_elastic; });
  o.energy = gather([&](int l) { return at(l).energy; });
  return o;
}

// Writes lanes [0, count) to out[0, count).
inline void store_lanes(const OutLanes& o, ContactOut* out, std::size_t count) {
  const auto put = [](Vec3& v, const LVec3& lv, std::size_t l) { v = Vec3(lv.x[l], lv.y[l], lv.z[l]); };
  for (std::size_t l = 0; l < count; ++l) {
    ContactOut& r = out[l];
    put(r.force, o.force, l);
    put(r.torque_i, o.torque_i, l);
    put(r.torque_j, o.torque_j, l);
    r.fn = o.fn[l];
    r.fn_elastic = o.fn_elastic[l];
    r.energy = o.energy[l];
  }
}

}  // namespace granum::kernels
