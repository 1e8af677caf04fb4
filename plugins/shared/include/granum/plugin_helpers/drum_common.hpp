#pragma once
// Shared by the drum observers (aor, regime; header-only, anonymous namespace: nothing is exported): the drum wall
// and its analysis frame, the sphere arrays as spans, and the bed metrics of docs/physics.md §9 — the fill level
// (fraction of the drum volume under the bed surface) and the bed's solid fraction.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>

#include "granum/analysis/angle_of_repose.hpp"
#include "granum/api/sim_view.hpp"
#include "granum/diagnostics.hpp"

namespace {
namespace drum {

using namespace granum;

// The named wall, or the first wall with a drum frame (radius and length > 0); nullptr if there is none.
inline const Wall* find(const SimView& v, const std::string& name, std::string* found_name = nullptr) {
  for (std::size_t k = 0; k < v.walls->size(); ++k) {
    const Wall* w = (*v.walls)[k];
    const std::string& n = (*v.wall_names)[k];
    if (!name.empty() ? n == name : (w->frame().radius > 0 && w->frame().length > 0)) {
      if (found_name) *found_name = n;
      return w;
    }
  }
  return nullptr;
}

inline DrumFrame analysis_frame(const Wall& w, const Vec3& gravity) {
  const Wall::Frame f = w.frame();
  DrumFrame d;
  d.axis = f.axis.normalized();
  d.base_centre = f.origin;
  d.gravity = gravity;
  d.radius = f.radius;
  d.length = f.length;
  return d;
}

inline Real max_radius(const SimView& v) {
  Real r = 0;
  for (Real x : v.state->spheres.radius) r = std::max(r, x);
  return r;
}

struct BedMetrics {
  bool ok = false;
  Real fill_level = 0;      // fraction of the drum volume under the bed surface
  Real solid_fraction = 0;  // particle volume / bed volume
  Real particle_volume = 0, bed_volume = 0, drum_volume = 0;
  std::size_t bodies = 0;
};

// The bed surface height above each column (columns along "up" = −g, cell = mean sphere radius) is the highest
// sphere surface point over the column centre; a point of a regular grid inside the drum (inside every wall) is under
// the bed when it lies below its column's surface. Resolution: `n` grid points across the drum diameter.
inline BedMetrics bed_metrics(const SimView& v, const Wall& drum_wall, int n = 64) {
  BedMetrics m;
  const auto& sp = v.state->spheres;
  const Wall::Frame f = drum_wall.frame();
  if (sp.size() == 0 || !(f.radius > 0) || !(f.length > 0)) return m;
  const Vec3 up = v.gravity.norm() > 0 ? Vec3(-v.gravity.normalized()) : Vec3(Vec3::UnitZ());
  Vec3 e1 = up.unitOrthogonal();
  Vec3 e2 = up.cross(e1);
  Real rmean = 0;
  for (Real r : sp.radius) rmean += r;
  rmean /= static_cast<Real>(sp.size());
  const Real cell = std::max(rmean, 1e-6);
  auto key = [&](Real a, Real b) {
    const auto i = static_cast<long long>(std::floor(a / cell)), j = static_cast<long long>(std::floor(b / cell));
    // column (i, j) packed into 64 bits; in unsigned arithmetic, as (i + 2^31) * 2^32 overflows a signed 64-bit
    // integer for every i >= 0 (C++20 converts the result back modulo 2^64: the same keys as before)
    const auto u = static_cast<std::uint64_t>(i + (1ll << 31)), w = static_cast<std::uint64_t>(j + (1ll << 31));
    return static_cast<long long>((u << 32) + w);
  };
  std::unordered_map<long long, Real> top;
  for (std::size_t s = 0; s < sp.size(); ++s) {
    const Vec3& x = sp.x[s];
    const Real r = sp.radius[s];
    const Real a = x.dot(e1), b = x.dot(e2), h = x.dot(up);
    const auto i0 = static_cast<long long>(std::floor((a - r) / cell)), i1 = static_cast<long long>(std::floor((a + r) / cell));
    const auto j0 = static_cast<long long>(std::floor((b - r) / cell)), j1 = static_cast<long long>(std::floor((b + r) / cell));
    for (long long i = i0; i <= i1; ++i)
      for (long long j = j0; j <= j1; ++j) {
        const Real ca = (static_cast<Real>(i) + 0.5) * cell, cb = (static_cast<Real>(j) + 0.5) * cell;
        const Real d2 = (ca - a) * (ca - a) + (cb - b) * (cb - b);
        if (d2 > r * r) continue;
        const Real t = h + std::sqrt(r * r - d2);
        const long long k = key(ca, cb);
        auto it = top.find(k);
        if (it == top.end()) top.emplace(k, t); else it->second = std::max(it->second, t);
      }
  }
  // Regular grid over the drum's bounding box.
  const Vec3 end = f.origin + f.length * f.axis;
  Vec3 lo, hi;
  for (int i = 0; i < 3; ++i) {
    const Real ext = f.radius * std::sqrt(std::max<Real>(0, 1 - f.axis[i] * f.axis[i]));
    lo[i] = std::min(f.origin[i], end[i]) - ext;
    hi[i] = std::max(f.origin[i], end[i]) + ext;
  }
  const Real h = 2 * f.radius / n;
  std::size_t inside = 0, under = 0;
  for (Real x = lo.x() + h / 2; x < hi.x(); x += h)
    for (Real y = lo.y() + h / 2; y < hi.y(); y += h)
      for (Real z = lo.z() + h / 2; z < hi.z(); z += h) {
        const Vec3 p(x, y, z);
        const Vec3 d = p - f.origin;
        const Real s = d.dot(f.axis);
        if (s <= 0 || s >= f.length || (d - s * f.axis).norm() >= f.radius) continue;
        ++inside;
        auto it = top.find(key(p.dot(e1), p.dot(e2)));
        if (it != top.end() && p.dot(up) <= it->second) ++under;
      }
  if (inside == 0) return m;
  m.drum_volume = kPi * f.radius * f.radius * f.length;
  m.fill_level = static_cast<Real>(under) / static_cast<Real>(inside);
  m.bed_volume = m.fill_level * m.drum_volume;
  for (std::size_t b = 0; b < v.state->bodies.size(); ++b)
    m.particle_volume += (*v.shapes)[static_cast<std::size_t>(v.state->bodies.shape[b])].volume;
  m.solid_fraction = m.bed_volume > 0 ? m.particle_volume / m.bed_volume : 0;
  m.bodies = v.state->bodies.size();
  m.ok = true;
  return m;
}

}  // namespace drum
}  // namespace
