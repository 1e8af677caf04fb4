#pragma once
// Shape generators produce particle templates (multi-sphere clumps) in size classes with number fractions.
// Mass, centre and inertia come from the core's union-volume integration, never from the plugin.
#include <string>
#include <utility>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/export.hpp"
#include "granum/api/body_template.hpp"

namespace granum {

// ShapeTemplate (granum/api/body_template.hpp): a generator fills offsets and radii in any frame; the core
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

// The generator of classes that are fixed when the scenario is read (what every shipped shape plugin returns): a
// factory computes the classes from its parameters and hands them over.
class FixedShapeClasses final : public ShapeGenerator {
 public:
  explicit FixedShapeClasses(std::vector<ShapeClass> c) : classes_(std::move(c)) {}
  std::vector<ShapeClass> classes() const override { return classes_; }

 private:
  std::vector<ShapeClass> classes_;
};

}  // namespace granum
