#pragma once
// Mass properties of a rigid body made of overlapping spheres (a clump), computed from the UNION of the spheres:
// overlapping volume is counted once (docs/physics.md §3.1: the naive sum doubles the mass of the paper's seeds).
#include <span>

#include "granum/core/types.hpp"

namespace granum {

struct MassProperties {
  Real volume = 0;          // m^3, union volume
  Real mass = 0;            // kg
  Vec3 com = Vec3::Zero();  // centre of mass in the input frame, m
  Mat3 inertia = Mat3::Zero();        // inertia tensor about the COM, axes of the input frame, kg m^2
  Vec3 principal_moments = Vec3::Zero();  // eigenvalues of `inertia`, ascending, kg m^2
  Mat3 principal_axes = Mat3::Identity(); // columns = principal directions in the input frame (right-handed)
  Real relative_error = 0;  // stated error bound of the integration (estimated, relative to volume)
  // How the numbers were obtained: true = closed form (one sphere, or spheres that do not overlap); false = column
  // integration (see below), with relative_error from comparing two resolutions.
  bool exact = false;
  Real voxel_edge = 0;      // m, grid spacing of the column integration (0 when exact)
};

struct MassPropertiesOptions {
  // Voxel edge as a fraction of the smallest radius. The integration error of the midpoint voxel rule falls as
  // O(h^2) for smooth parts; 1/40 gives < 0.1 % on the paper's seeds.
  Real voxel_fraction_of_min_radius = 1.0 / 40.0;
  // Results are cached keyed by the exact bytes of (centres, radii, density, options): a simulation asks once per
  // template but several callers (engine, inserter, observers) may ask for the same template.
  bool use_cache = true;
};

// Union mass properties of spheres (centres, radii) of uniform density.
//
// Method (overlapping case): a 2-D midpoint grid of edge h = fraction * r_min over the bounding box in the two
// directions across the longest bounding-box axis; along that axis every grid column is integrated EXACTLY (the
// chord of each sphere is an interval, the union of intervals is merged, and ∫1, ∫z, ∫z² over it are closed form).
// So only the cross-section is discretised, which makes the error far smaller than a 3-D voxel count at the same h.
// Each column is treated as a prism of constant chord, so the polynomial weights (u, u², uv) are integrated exactly
// over the cell. relative_error = max(|ΔV|/V, ‖ΔI‖/‖I‖) between h and 2h (a conservative bound for a convergent
// rule of order ≥ 1). Throws std::invalid_argument on mismatched sizes, non-positive radii/density, non-finite input.
MassProperties union_mass_properties(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                     const MassPropertiesOptions& options = {});

// Eigen-decomposition helper shared with the template builder: fills principal_moments (ascending) and
// principal_axes (right-handed; columns 0 and 1 have their largest-magnitude component positive, column 2 = 0 × 1,
// so the result is deterministic) from `inertia`.
void compute_principal_axes(MassProperties& props);

}  // namespace granum
