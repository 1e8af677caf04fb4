// The paper's 7-sphere collinear seed (reading documented in multisphere_axial.hpp).
#include "granum/geometry/multisphere_axial.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace granum {

AxialSeedGeometry axial_seed_geometry(Real length, Real width, std::span<const Real> reductions) {
  if (!(length > 0) || !(width > 0) || !std::isfinite(length) || !std::isfinite(width))
    throw std::invalid_argument("axial seed: length and width must be positive");
  const std::size_t n = reductions.size();
  AxialSeedGeometry g;
  if (n == 0) {  // a single sphere: it must be as long as it is wide
    if (std::abs(length - width) > 1e-12 * length)
      throw std::invalid_argument("axial seed: with no side spheres the length must equal the width");
    g.positions = {0};
    g.diameters = {width};
    return g;
  }
  const Real r_outer = (width - reductions[n - 1]) / 2;
  g.spacing = (length / 2 - r_outer) / static_cast<Real>(n);
  if (!(g.spacing > 0))
    throw std::invalid_argument("axial seed: L/2 must exceed the outer radius (length " + std::to_string(length) +
                                ", width " + std::to_string(width) + ")");
  // Order: outer-left ... centre ... outer-right.
  for (std::size_t i = n; i-- > 0;) {
    g.positions.push_back(-static_cast<Real>(i + 1) * g.spacing);
    g.diameters.push_back(width - reductions[i]);
  }
  g.positions.push_back(0);
  g.diameters.push_back(width);
  for (std::size_t i = 0; i < n; ++i) {
    g.positions.push_back(static_cast<Real>(i + 1) * g.spacing);
    g.diameters.push_back(width - reductions[i]);
  }
  for (std::size_t i = 0; i < g.diameters.size(); ++i) {
    if (!(g.diameters[i] > 0))
      throw std::invalid_argument("axial seed: side sphere diameter " + std::to_string(g.diameters[i]) + " m <= 0");
    if (std::abs(g.positions[i]) + g.diameters[i] / 2 > length / 2 * (1 + 1e-12))
      throw std::invalid_argument("axial seed: sphere " + std::to_string(i) +
                                  " sticks out beyond the seed tips; the reductions do not fit this L x W");
  }
  return g;
}

ShapeTemplate make_axial_template(std::span<const Real> positions, std::span<const Real> diameters, Real density,
                                  const MassPropertiesOptions& options) {
  if (positions.size() != diameters.size() || positions.empty())
    throw std::invalid_argument("axial template: positions and diameters must be non-empty and of equal size");
  std::vector<Vec3> c;
  std::vector<Real> r;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    c.emplace_back(positions[i], 0, 0);
    r.push_back(diameters[i] / 2);
  }
  return make_shape_template(c, r, density, options);
}

ShapeTemplate make_axial_seed(Real length, Real width, Real density, std::span<const Real> reductions,
                              const MassPropertiesOptions& options) {
  const AxialSeedGeometry g = axial_seed_geometry(length, width, reductions);
  return make_axial_template(g.positions, g.diameters, density, options);
}

}  // namespace granum
