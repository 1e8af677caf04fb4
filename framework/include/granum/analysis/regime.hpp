#pragma once
// Rotating-drum flow regime: Froude number and Mellmann's (2001, Powder Technol. 118:251) regime windows
// (docs/physics.md §5.2), plus a free-surface shape indicator: the AOR method assumes a flat (rolling) surface; a
// cascading bed has an S-shaped (kidney) surface; a bowed or stepped (scattered) surface is not rolling either.
#include <optional>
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
  Real min_r_squared = 0.95;      // linear-fit R² below this → scattered (0 = off)
  // The shell band: profile points farther than drum_radius − shell_band from the drum axis (in-plane distance from
  // the origin of the profile coordinates, which lies on the axis) are dropped. There the upper envelope is the shell
  // arc and the particles lying against it, not the free surface: it bends the profile ends down at the upper end
  // and up at the toe in every regime, and in a small drum (D ≈ 17 seed widths) that bend alone exceeds the
  // ratio limits. 0 (or drum_radius ≤ 0) = keep every point.
  Real drum_radius = 0;           // m
  Real shell_band = 0;            // m
  // Grain-scale roughness (m; 0 = none: pure ratios, as for a smooth curve). The sagitta and S amplitude are
  // compared with max(ratio × length, roughness): a deviation from a straight line smaller than about one particle
  // diameter cannot be told from the roughness of a flat granular surface. And the scatter about the line is judged
  // against it: rms residual > max_rms_roughness × roughness = scattered (a stepped or humped surface). The envelope
  // of a flat bed scatters by about half a grain diameter (the rolling demo drum: 0.47–0.89, median 0.62 mean sphere
  // diameters over 56 checks; at Fr = 0.21, cataracting: median 0.93). Unlike R² = 1 − rms²/var(y), this does not
  // depend on the slope and length of the profile (a steep stepped surface keeps a high R², a shallow flat one in a
  // small drum gets a low one).
  Real roughness = 0;             // m
  Real max_rms_roughness = 0.75;  // rms residual / roughness above this → scattered (only with roughness > 0)
};

struct SurfaceShape {
  Real r_squared = 0;    // linear fit over the profile kept (every point with enough particles, outside the shell band)
  Real sagitta = 0;      // m, bow: midpoint of the profile vs its chord (1.5 a2 in the Legendre fit)
  Real s_amplitude = 0;  // m, S-shape: a3 of the Legendre fit (P3 = ±1 at the ends)
  Real length = 0;       // m, x-extent of the profile kept
  Real rms_residual = 0; // m, of the linear fit
  Real bow_tolerance = 0, s_tolerance = 0;  // m, the limits applied: max(ratio × length, roughness)
  std::size_t points = 0;                   // profile points kept
  bool bowed = false;    // |sagitta| above its tolerance
  bool s_shaped = false; // |S-amplitude| above its tolerance: the kidney surface of a cascading bed
  bool scattered = false;// R² < min_r_squared, or rms residual > max_rms_roughness × roughness
  bool flat = false;     // none of the three: a rolling-regime surface
};

// Uses every profile point with count ≥ min_count outside the shell band (the S of a cascading bed shows towards the
// ends, so no fraction is trimmed). Throws std::invalid_argument with fewer than 4 points.
SurfaceShape classify_surface(std::span<const ProfilePoint> profile, const SurfaceShapeOptions& options = {},
                              std::size_t min_count = 2);

// What the free surface says about the regime: rolling when flat, cascading when S-shaped (kidney); nullopt when it
// is bowed or scattered but not S-shaped (not a rolling surface, the regime is not identified from the shape alone).
std::optional<DrumRegime> surface_regime(const SurfaceShape& shape);

// The check of observer/regime on a snapshot: the whole profile (AorResult::profile of measure_angle_of_repose: every
// bin, whatever its own fit trims) of a slab 4 r_max thick at mid-length of the drum (frame.length and frame.radius
// > 0 required), classified with drum_radius = frame.radius and, where options leave them ≤ 0, shell_band = 2 r_max
// (one width of the widest particle) and roughness = the mean diameter of the slab's spheres. Throws
// std::invalid_argument when the profile has fewer than 4 usable points.
SurfaceShape classify_drum_surface(std::span<const Vec3> centres, std::span<const Real> radii, const DrumFrame& frame,
                                   SurfaceShapeOptions options = {});

}  // namespace granum
