#pragma once
// Angle of repose of a drum bed as the paper measures it (docs/physics.md §9.3): particles in a slab next to the chosen end
// wall (by default the base = the drum material side), projected onto the cross-section plane, the free-surface
// profile digitised along the surface, the profile ends near the shell discarded, a least-squares line fitted, and
// AOR = atan(|slope|) against the in-plane horizontal.
//
// Frame (works for any drum orientation, e.g. the paper's α = 90° (axis horizontal) and α = 45° (axis raised 45°,
// base below the cover)): a = drum axis (base → cover), g = gravity.
//   y ("up")         = −(g − (g·a) a) / |…|   — the steepest-ascent direction within the cross-section plane
//   x ("horizontal") = y × a = (a × g)/|a × g| — the one horizontal direction lying in the cross-section plane
// (x, y, a) is right-handed, so the picture is the view from the cover looking at the base (what the camera sees
// through the acrylic cover), x to the right, y up. For a tilted drum the plane is tilted; the angle is then the
// slope within that plane against its horizontal line, which is what a camera on the drum axis digitises. The frame
// is undefined when the axis is vertical (a ∥ g): then an exception is thrown.
#include <span>
#include <string>
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

struct DrumFrame {
  Vec3 axis = Vec3::UnitZ();              // unit vector from the base (material side) to the cover
  Vec3 base_centre = Vec3::Zero();        // centre of the base disc: origin of the projected coordinates
  Vec3 gravity = Vec3(0, -9.81, 0);       // m/s²
  Real radius = 0;                        // inner radius, m (pictures; 0 = unknown)
  Real length = 0;                        // inner length, m (for a slab at the cover; 0 = unknown)
};

// The paper's drum: plate angle alpha (90° = vertical plate, axis horizontal; 45° = axis raised 45°, base below the
// cover). `horizontal` = direction of the axis when alpha = 90° (made orthogonal to g); gravity as given.
DrumFrame drum_frame_from_plate_angle(Real alpha_deg, Real radius, Real length, const Vec3& base_centre,
                                      const Vec3& gravity, const Vec3& horizontal);

struct CrossSectionAxes {
  Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), a = Vec3::UnitZ();
};
CrossSectionAxes cross_section_axes(const DrumFrame& frame);

struct AorOptions {
  Real slab_start = 0;      // m, measured from the base plane along the axis (for the cover: length − thickness)
  Real slab_thickness = 0;  // m; ≤ 0: 4 × the largest radius = two widths of the widest seed (its width = 2 r_max)
  Real bin_width = 0;       // m, profile sampling interval along x; ≤ 0: the mean radius
  Real trim_fraction = 0.2; // of the profile's x-extent discarded at EACH end (the bed meets the curved shell there)
  // A bin counts the slab discs covering its centre (the bed column under it); bins with fewer are dropped: a lone
  // particle (stray, or the thin edge of the bed) is not the bed surface.
  std::size_t min_particles_per_bin = 2;
  // Profile points within this distance of the shell (in the cross-section, from the drum centre) are dropped before
  // trimming: there the envelope follows the shell, not the pile. At 45° the turning base drags the pile next to it
  // up the shell, and a fit through those points measures a chord of the shell arc. ≤ 0: 2 r_max (one width of the
  // widest particle). Needs frame.radius > 0; without it no band is dropped.
  Real shell_band = 0;
  // The fitted points must span at least this fraction of the fitted line's chord across the drum, or the sample is
  // not a measurement of the pile's slope (ok = false, fitted = true, message says why). 0 = no check.
  Real min_chord_fraction = 0.25;
  // After a fit, drop points with |residual| > k·σ and refit (≤ 3 passes); σ = 1.4826 × median |residual| (robust:
  // several stray particles cannot mask each other). A flat bed's envelope ripple stays well inside 3.5 σ. 0 = off.
  Real outlier_sigma = 3.5;
};

struct ProfilePoint {
  Real x = 0, y = 0;        // in-plane coordinates, m
  std::size_t count = 0;    // slab discs covering the bin centre
  bool used = false;        // kept for the fit (not trimmed, not an outlier)
  // Why a point was not used: too few discs, in the shell band, trimmed at an end, or rejected as an outlier.
  enum class Drop : unsigned char { none, sparse, shell_band, trimmed, outlier } drop = Drop::none;
};

struct ProjectedDisc {
  Real x = 0, y = 0, r = 0;
};

struct AorResult {
  bool ok = false;          // a valid measurement: fitted, and the fit spans enough of the chord
  bool fitted = false;      // a line was fitted (slope, intercept, r_squared set), valid or not
  std::string message;      // why not ok
  Real angle_deg = 0;       // atan(|slope|)
  Real slope = 0, intercept = 0, r_squared = 0;
  std::size_t points_used = 0;
  std::size_t particles_in_slab = 0;
  Real fit_x_min = 0, fit_x_max = 0;  // x-range of the used points
  Real shell_band = 0;                // m, the band applied (0: none)
  Real shell_share = 0;               // share of the profile points with enough discs that lay in the shell band
  Real chord_length = 0;              // m, length of the fitted line across the drum circle (0: radius unknown)
  Real usable_chord = 0;              // m, length along the fitted line spanned by the used points
  Real chord_fraction = 0;            // usable_chord / chord_length (0 when the radius is unknown)
  std::vector<ProfilePoint> profile;  // every non-empty bin, in x order
  std::vector<ProjectedDisc> slab;    // the slab's particles projected (for the picture)
  CrossSectionAxes axes;
};

// The free-surface profile: for each bin centre x_b the upper envelope of the projected discs,
// max_i (y_i + sqrt(r_i² − (x_b − x_i)²)) over discs covering x_b — the outermost particle surface point seen at
// x_b, like the paper's boundary digitised every 0.05 mm. (max(y_i + r_i) per bin would shift every point uphill by
// half a bin on an inclined surface; the envelope does not.) Spheres are world-frame centres and radii.
AorResult measure_angle_of_repose(std::span<const Vec3> centres, std::span<const Real> radii, const DrumFrame& frame,
                                  const AorOptions& options = {});

}  // namespace granum
