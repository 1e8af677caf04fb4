#include "ellipsoid_clump.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace granum::clump {

namespace {

// Where the centre of the outer sphere goes on a semi-axis `a` when every sphere's radius is the ellipse's half
// thickness c sqrt(1 - x^2 / a^2) at its centre: its surface reaches the tip when x + c sqrt(1 - x^2/a^2) = a, i.e.
// x = a (a^2 - c^2) / (a^2 + c^2).
Real outer_centre(Real a, Real c) { return a * (a * a - c * c) / (a * a + c * c); }

}  // namespace

int default_rows(Real width, Real thickness) { return width < 1.1 * thickness ? 1 : 3; }

Spheres ellipsoid_clump(Real length, Real width, Real thickness, int rows, int per_row) {
  if (!(length >= width && width >= thickness && thickness > 0))
    throw std::invalid_argument(fmt::format("needs length >= width >= thickness > 0 (got {:g} x {:g} x {:g} m)", length,
                                            width, thickness));
  if (rows < 1 || rows % 2 == 0 || per_row < 1 || per_row % 2 == 0)
    throw std::invalid_argument(fmt::format("rows and per_row must be odd and positive (got {} and {}): an odd count "
                                            "puts a sphere at the centre, where the seed is thickest",
                                            rows, per_row));
  const Real a = length / 2, b = width / 2, c = thickness / 2;
  Spheres s;
  const Real y_out = rows > 1 ? outer_centre(b, c) : 0;
  if (y_out == 0) rows = 1;  // a round cross-section (W = T): the rows would coincide
  for (int j = 0; j < rows; ++j) {
    const Real y = rows > 1 ? -y_out + 2 * y_out * j / (rows - 1) : 0;
    const Real shrink = std::sqrt(std::max<Real>(0, 1 - y * y / (b * b)));
    const Real aj = a * shrink, cj = c * shrink;  // the ellipse the plane at y cuts from the ellipsoid
    const Real x_out = per_row > 1 ? outer_centre(aj, cj) : 0;
    const int n = x_out > 0 ? per_row : 1;  // a round section along the row (L = T there): one sphere
    for (int k = 0; k < n; ++k) {
      const Real x = n > 1 ? -x_out + 2 * x_out * k / (n - 1) : 0;
      const Real r = cj * std::sqrt(std::max<Real>(0, 1 - x * x / (aj * aj)));
      if (!(r > 0)) continue;
      s.centres.emplace_back(x, y, 0);
      s.radii.push_back(r);
    }
  }
  return s;
}

}  // namespace granum::clump
