#pragma once
// Building a body template (granum/api/body_template.hpp) from spheres given in any frame.
#include <span>
#include <vector>

#include "granum/api/body_template.hpp"
#include "granum/core/types.hpp"
#include "granum/geometry/mass_properties.hpp"

namespace granum {

// Computes the union mass properties of the spheres, then translates them to the COM and rotates them onto the
// principal axes (ascending moments: body x = axis of the smallest moment, i.e. the long axis of an elongated seed).
ShapeTemplate make_shape_template(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                  const MassPropertiesOptions& options = {});

}  // namespace granum
