#pragma once
// Synthetic drum beds with a known free-surface slope, shared by the analysis tests.
#include <cmath>
#include <random>
#include <vector>

#include "granum/analysis/angle_of_repose.hpp"

namespace granum::test {

struct Bed {
  std::vector<Vec3> centres;  // world frame
  std::vector<Real> radii;
};

// Hexagonal layers of spheres (radius r, jitter ±jitter) in a drum of radius R, in drum-local coordinates (x, y, s)
// mapped to the world by `to_world`. Layers with s < far_from fill below y = tan(angle)·x; layers beyond are flat
// (y < 0), so a wrong slab selection shows as a wrong angle.
template <class ToWorld>
Bed make_bed(Real angle_deg, Real R, Real length, Real r, Real jitter, Real far_from, ToWorld to_world,
             unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  Bed bed;
  const Real spacing = 2 * r, row = spacing * std::sqrt(3.0) / 2;
  int layer = 0;
  for (Real s = r; s <= length - r; s += spacing, ++layer) {
    const Real m = s < far_from ? std::tan(angle_deg / kDegPerRad) : 0.0;
    int irow = 0;
    for (Real y = -R; y <= R; y += row, ++irow) {
      const Real shift = (irow % 2) * r + (layer % 2) * r * 0.5;
      for (Real x = -R + shift; x <= R; x += spacing) {
        const Real xj = x + jitter * u(rng), yj = y + jitter * u(rng), sj = s + jitter * 0.5 * u(rng);
        if (std::hypot(xj, yj) > R - r) continue;
        if (yj > m * xj - r) continue;
        bed.centres.push_back(to_world(Vec3(xj, yj, sj)));
        bed.radii.push_back(r * (1 + 0.05 * u(rng)));
      }
    }
  }
  return bed;
}

}  // namespace granum::test
