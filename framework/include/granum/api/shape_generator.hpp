#pragma once
// Shape generators produce particle templates (multi-sphere clumps) in size classes with number fractions.
// Mass, centre and inertia come from the core's union-volume integration, never from the plugin.
#include <string>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/export.hpp"
#include "granum/geometry/shape_template.hpp"

namespace granum {

// ShapeTemplate (granum/geometry/shape_template.hpp): a generator fills offsets and radii in any frame; the core
// recentres them on the COM and principal axes and fills mass_properties.
struct ShapeClass {
  std::string label;          // e.g. "6.50x3.50 mm"
  ShapeTemplate shape;
  Real fraction = 1;          // number fraction within this generator (sums to 1)
};

class GRANUM_API ShapeGenerator {
 public:
  virtual ~ShapeGenerator();
  virtual std::vector<ShapeClass> classes() const = 0;
};

}  // namespace granum
