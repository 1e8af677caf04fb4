#pragma once
// A seed of measured length L, width W and thickness T (L >= W >= T) as a clump of spheres in the ellipsoid with
// those axes: `rows` rows across the width (odd), `per_row` spheres along each row (odd), every sphere as thick as
// the ellipsoid where it sits, the outer spheres of each row and the outer rows touching the ellipsoid's tips, so that
// the clump's length, width and thickness are L, W and T exactly.
#include <string>
#include <vector>

#include "granum/core/types.hpp"

namespace granum::clump {

struct Spheres {
  std::vector<Vec3> centres;
  std::vector<Real> radii;
};

// Throws std::invalid_argument (with the reason) for axes out of order or counts that are not odd and positive.
Spheres ellipsoid_clump(Real length, Real width, Real thickness, int rows, int per_row);
// The row count that suits a cross-section W x T: 1 when it is nearly round (W < 1.1 T), else 3.
int default_rows(Real width, Real thickness);

}  // namespace granum::clump
