#pragma once
// The paper's seed model (docs/physics.md §3.1, §9): 7 collinear spheres — a central sphere of diameter = seed width W and,
// on each side, spheres with diameters W − 0.30, W − 0.80, W − 1.60 mm — equally spaced so that the outer sphere
// surfaces span the seed length L. The paper says only "diameters decreased 0.30, 0.80, 1.60 mm from the central
// sphere"; equal spacing and central diameter = W is our reading (self-consistent because L − W = 3.0 mm for every
// Table 4 size: spacing 0.7667 mm, smallest radius 0.575 mm). The reductions are a parameter; explicit positions and
// diameters can be given instead.
#include <array>
#include <span>
#include <vector>

#include "granum/geometry/shape_template.hpp"

namespace granum {

// Diameter reductions of the side spheres relative to the central one, inner to outer, m (the paper's values).
inline constexpr std::array<Real, 3> kPaperDiameterReductions = {0.30e-3, 0.80e-3, 1.60e-3};

struct AxialSeedGeometry {
  std::vector<Real> positions;  // sphere centres along the seed axis, m, from −x_outer to +x_outer (symmetric)
  std::vector<Real> diameters;  // m
  Real spacing = 0;             // centre-to-centre distance, m
};

// With n = reductions.size() spheres per side: outer radius r_o = (W − reductions.back())/2, outermost centre at
// L/2 − r_o = n s, hence s = (L/2 − r_o)/n. Throws std::invalid_argument if a diameter is ≤ 0, s ≤ 0, or an inner
// sphere would stick out beyond ±L/2 (then the seed would not have length L).
AxialSeedGeometry axial_seed_geometry(Real length, Real width,
                                      std::span<const Real> diameter_reductions = kPaperDiameterReductions);

// Template (body frame, body x = seed axis) of the seed above, density in kg/m³.
ShapeTemplate make_axial_seed(Real length, Real width, Real density,
                              std::span<const Real> diameter_reductions = kPaperDiameterReductions,
                              const MassPropertiesOptions& options = {});

// Template from explicit positions along the axis and diameters (a scenario that gives its own clump).
ShapeTemplate make_axial_template(std::span<const Real> positions, std::span<const Real> diameters, Real density,
                                  const MassPropertiesOptions& options = {});

}  // namespace granum
