#pragma once
// Mass properties of a rigid body made of overlapping spheres (a clump), computed from the UNION of the spheres:
// overlapping volume is counted once (PHYSICS.md §3.1: the naive sum doubles the mass of the paper's seeds).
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
};

struct MassPropertiesOptions {
  // Voxel edge as a fraction of the smallest radius. The integration error of the midpoint voxel rule falls as
  // O(h^2) for smooth parts; 1/40 gives < 0.1 % on the paper's seeds.
  Real voxel_fraction_of_min_radius = 1.0 / 40.0;
};

// Union mass properties of spheres (centres, radii) of uniform density.
MassProperties union_mass_properties(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                     const MassPropertiesOptions& options = {});

}  // namespace granum
