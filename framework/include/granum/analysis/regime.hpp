#pragma once
// Rotating-drum flow regime: Froude number and Mellmann's (2001, Powder Technol. 118:251) regime windows
// (PHYSICS.md §5.2), plus a free-surface shape indicator: the AOR method assumes a flat (rolling) surface; a
// cascading bed has an S-shaped (kidney) surface, a slumping bed a bowed one.
#include <span>
#include <string_view>
#include <vector>

#include "granum/analysis/angle_of_repose.hpp"

namespace granum {

Real froude_number(Real omega_rad_s, Real radius, Real g = 9.81);  // Fr = ω² R / g
Real rpm_to_rad_per_s(Real rpm);

enum class DrumRegime { SlippingOrSurging, Slumping, Rolling, Cascading, Cataracting, Centrifuging };
std::string_view regime_name(DrumRegime r);

// Mellmann's windows overlap (slipping/surging Fr < 1e-4, slumping 1e-5–1e-3, rolling 1e-4–1e-2, cascading
// 1e-3–1e-1, cataracting 0.1–1, centrifuging ≥ 1; rolling also needs a filling > ~0.1 and enough wall friction).
// compatible_regimes: every window containing Fr. nominal_regime: the slowest regime whose upper bound exceeds Fr,
// counting slipping only below slumping's lower bound (1e-5), i.e. < 1e-5 slipping/surging, < 1e-3 slumping, < 1e-2
// rolling, < 0.1 cascading, < 1 cataracting, else centrifuging. The paper's drum (5 rpm, R = 75 mm): Fr = 2.1e-3 →
// rolling (also inside the cascading window: whether it rolls is decided by the surface shape below).
std::vector<DrumRegime> compatible_regimes(Real froude);
DrumRegime nominal_regime(Real froude);

struct SurfaceShapeOptions {
  Real max_bow_ratio = 0.02;      // |sagitta| / profile length above this → curved
  Real max_s_ratio = 0.02;        // |S-amplitude| / profile length above this → S-shaped
  Real min_r_squared = 0.95;
};

struct SurfaceShape {
  Real r_squared = 0;   // linear fit over the whole (untrimmed) profile
  Real sagitta = 0;     // m, bow: midpoint of the profile vs its chord (1.5 a2 in the Legendre fit)
  Real s_amplitude = 0; // m, S-shape: a3 of the Legendre fit (P3 = ±1 at the ends)
  Real length = 0;      // m, x-extent of the profile
  bool flat = false;    // all three criteria met: a rolling-regime surface
};

// Uses every profile point with count ≥ min_count (the untrimmed profile: the S of a cascading bed shows at the
// ends). Throws std::invalid_argument with fewer than 4 points.
SurfaceShape classify_surface(std::span<const ProfilePoint> profile, const SurfaceShapeOptions& options = {},
                              std::size_t min_count = 2);

}  // namespace granum
