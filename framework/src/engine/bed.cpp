// The shape check of a warm start (granum/engine/bed.hpp): a bed's bodies must be made of the scenario's spheres.
#include <fmt/format.h>

#include "granum/api/sim_view.hpp"
#include "granum/engine/bed.hpp"

namespace granum {

std::string bed_shape_mismatch(const Bed& bed, const std::vector<ShapeLibraryEntry>& shapes) {
  if (bed.shape_classes != shapes.size())
    return fmt::format("the bed has {} shape classes, the scenario {}: the shape catalogue differs", bed.shape_classes,
                       shapes.size());
  std::size_t s = 0;
  for (std::size_t k = 0; k < bed.bodies(); ++k) {
    const auto& radii = shapes[static_cast<std::size_t>(bed.shape[k])].shape.radii;
    for (std::size_t i = 0; i < radii.size(); ++i, ++s)
      if (s >= bed.sphere_radius.size() || bed.sphere_radius[s] != radii[i])
        return fmt::format("body {} (shape class {}) is not made of the scenario's spheres: the shape catalogue "
                           "differs", k, bed.shape[k]);
  }
  if (s != bed.sphere_radius.size())
    return fmt::format("the bed has {} spheres, the scenario's shapes give {}: the shape catalogue differs",
                       bed.sphere_radius.size(), s);
  return {};
}

}  // namespace granum
