#pragma once
// Least-squares fits used by the AOR and regime analyses.
#include <array>
#include <span>

#include "granum/core/types.hpp"

namespace granum {

struct LineFit {
  Real slope = 0;
  Real intercept = 0;
  Real r_squared = 0;  // 1 − SS_res/SS_tot (1 for a perfect fit; 0 when SS_tot = 0)
  Real rms_residual = 0;
  std::size_t n = 0;
};

// Ordinary least squares y = slope x + intercept (centred sums, so large offsets do not lose precision).
// Throws std::invalid_argument for fewer than 2 points, mismatched sizes or all x equal.
LineFit fit_line(std::span<const Real> x, std::span<const Real> y);

// Least squares in the Legendre basis on t = (x − x_mid)/(half span) ∈ [−1, 1]:
// y ≈ a0 P0 + a1 P1 + a2 P2 + a3 P3 (P2 = (3t² − 1)/2, P3 = (5t³ − 3t)/2). a2 measures the bow (curvature) and a3 the
// S-shape of a profile, independently of its slope. Needs ≥ 4 points with distinct x.
std::array<Real, 4> fit_legendre3(std::span<const Real> x, std::span<const Real> y);

}  // namespace granum
