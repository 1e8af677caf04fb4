#pragma once
// Mass properties of a rigid body made of overlapping spheres (a clump), computed from the UNION of the spheres:
// overlapping volume is counted once (docs/physics.md §3.1: the naive sum doubles the mass of the paper's seeds).
// The result types (MassProperties, MassPropertiesOptions) are part of the plugin API: granum/api/body_template.hpp.
#include <span>

#include "granum/api/body_template.hpp"
#include "granum/core/types.hpp"

namespace granum {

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
