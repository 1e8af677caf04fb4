#pragma once
// The rigid multi-sphere body template a shape generator hands to the core, and its mass properties: plain data of
// the plugin API. The geometry module computes them (geometry/mass_properties.hpp: union_mass_properties,
// geometry/shape_template.hpp: make_shape_template); the core's registry and every shape plugin only hold them.
//
// A template lives in its own body frame: centre of mass at the origin, body axes = principal axes (EDEM requires
// this of multi-sphere templates, docs/physics.md §3.1), so the engine can use a diagonal inertia.
#include <vector>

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
  // integration (geometry/mass_properties.hpp), with relative_error from comparing two resolutions.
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

struct ShapeTemplate {
  std::vector<Vec3> offsets;  // sphere centres in the body frame, m
  std::vector<Real> radii;    // m
  // In the body frame: com = 0, inertia = diag(principal_moments) (ascending), principal_axes = Identity.
  MassProperties mass_properties;
  // Rotation that took the input frame to the body frame: offset_body = body_from_input * (centre_input - com_input).
  Mat3 body_from_input = Mat3::Identity();
  Vec3 com_input = Vec3::Zero();  // COM in the frame the spheres were given in
};

}  // namespace granum
