// Body-frame template: union mass properties, then translate to the COM and rotate onto the principal axes.
#include "granum/geometry/shape_template.hpp"

namespace granum {

ShapeTemplate make_shape_template(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                  const MassPropertiesOptions& options) {
  const MassProperties in = union_mass_properties(centres, radii, density, options);
  ShapeTemplate t;
  t.com_input = in.com;
  t.body_from_input = in.principal_axes.transpose();  // columns of principal_axes are the body axes
  t.offsets.reserve(centres.size());
  for (const Vec3& c : centres) {
    Vec3 o = t.body_from_input * (c - in.com);
    // Round-off of the eigenvectors leaves ~1e-19 m off-axis components for collinear seeds; clean them so a
    // symmetric template stays exactly symmetric (irrelevant physically, but keeps outputs reproducible/readable).
    for (int d = 0; d < 3; ++d)
      if (std::abs(o[d]) < 1e-15) o[d] = 0;
    t.offsets.push_back(o);
  }
  t.radii.assign(radii.begin(), radii.end());
  t.mass_properties = in;
  t.mass_properties.com = Vec3::Zero();
  t.mass_properties.inertia = in.principal_moments.asDiagonal();
  t.mass_properties.principal_axes = Mat3::Identity();
  return t;
}

}  // namespace granum
