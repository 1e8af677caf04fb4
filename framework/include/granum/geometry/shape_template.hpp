#pragma once
// A rigid multi-sphere body template in its own body frame: centre of mass at the origin, body axes = principal
// axes (EDEM requires this of multi-sphere templates, docs/physics.md §3.1), so the engine can use a diagonal inertia.
#include <span>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/geometry/mass_properties.hpp"

namespace granum {

struct ShapeTemplate {
  std::vector<Vec3> offsets;  // sphere centres in the body frame, m
  std::vector<Real> radii;    // m
  // In the body frame: com = 0, inertia = diag(principal_moments) (ascending), principal_axes = Identity.
  MassProperties mass_properties;
  // Rotation that took the input frame to the body frame: offset_body = body_from_input * (centre_input - com_input).
  Mat3 body_from_input = Mat3::Identity();
  Vec3 com_input = Vec3::Zero();  // COM in the frame the spheres were given in
};

// Computes the union mass properties of the spheres, then translates them to the COM and rotates them onto the
// principal axes (ascending moments: body x = axis of the smallest moment, i.e. the long axis of an elongated seed).
ShapeTemplate make_shape_template(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                  const MassPropertiesOptions& options = {});

}  // namespace granum
