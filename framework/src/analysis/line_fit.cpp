// Least-squares line and cubic Legendre fits.
#include "granum/analysis/line_fit.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granum {

LineFit fit_line(std::span<const Real> x, std::span<const Real> y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y differ in size");
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("fit_line: need at least 2 points");
  Real mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<Real>(n);
  my /= static_cast<Real>(n);
  Real sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Real dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: all x are equal");
  LineFit f;
  f.n = n;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  const Real ss_res = std::max<Real>(0, syy - f.slope * sxy);
  f.r_squared = syy > 0 ? 1 - ss_res / syy : 0;
  f.rms_residual = std::sqrt(ss_res / static_cast<Real>(n));
  return f;
}

std::array<Real, 4> fit_legendre3(std::span<const Real> x, std::span<const Real> y) {
  if (x.size() != y.size() || x.size() < 4) throw std::invalid_argument("fit_legendre3: need >= 4 points");
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const Real mid = 0.5 * (*lo + *hi), half = 0.5 * (*hi - *lo);
  if (!(half > 0)) throw std::invalid_argument("fit_legendre3: all x are equal");
  Eigen::MatrixXd a(x.size(), 4);
  Eigen::VectorXd b(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Real t = (x[i] - mid) / half;
    a(i, 0) = 1;
    a(i, 1) = t;
    a(i, 2) = 0.5 * (3 * t * t - 1);
    a(i, 3) = 0.5 * (5 * t * t * t - 3 * t);
    b[i] = y[i];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  return {c[0], c[1], c[2], c[3]};
}

}  // namespace granum
