// Froude number, Mellmann's regime windows, and the free-surface shape indicator.
#include "granum/analysis/regime.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granum/analysis/line_fit.hpp"

namespace granum {

Real froude_number(Real omega, Real radius, Real g) { return omega * omega * radius / g; }
Real rpm_to_rad_per_s(Real rpm) { return rpm * 2 * kPi / 60; }

std::string_view regime_name(DrumRegime r) {
  switch (r) {
    case DrumRegime::SlippingOrSurging: return "slipping/surging";
    case DrumRegime::Slumping: return "slumping";
    case DrumRegime::Rolling: return "rolling";
    case DrumRegime::Cascading: return "cascading";
    case DrumRegime::Cataracting: return "cataracting";
    case DrumRegime::Centrifuging: return "centrifuging";
  }
  return "unknown";
}

std::vector<DrumRegime> compatible_regimes(Real fr) {
  std::vector<DrumRegime> r;
  if (fr < 1e-4) r.push_back(DrumRegime::SlippingOrSurging);
  if (fr > 1e-5 && fr < 1e-3) r.push_back(DrumRegime::Slumping);
  if (fr > 1e-4 && fr < 1e-2) r.push_back(DrumRegime::Rolling);
  if (fr > 1e-3 && fr < 1e-1) r.push_back(DrumRegime::Cascading);
  if (fr > 1e-1 && fr < 1) r.push_back(DrumRegime::Cataracting);
  if (fr >= 1) r.push_back(DrumRegime::Centrifuging);
  return r;
}

DrumRegime nominal_regime(Real fr) {
  if (fr < 1e-5) return DrumRegime::SlippingOrSurging;
  if (fr < 1e-3) return DrumRegime::Slumping;
  if (fr < 1e-2) return DrumRegime::Rolling;
  if (fr < 1e-1) return DrumRegime::Cascading;
  if (fr < 1) return DrumRegime::Cataracting;
  return DrumRegime::Centrifuging;
}

SurfaceShape classify_surface(std::span<const ProfilePoint> profile, const SurfaceShapeOptions& opt,
                              std::size_t min_count) {
  std::vector<Real> x, y;
  for (const ProfilePoint& p : profile)
    if (p.count >= min_count) {
      x.push_back(p.x);
      y.push_back(p.y);
    }
  if (x.size() < 4) throw std::invalid_argument("classify_surface: need at least 4 profile points");
  SurfaceShape s;
  s.r_squared = fit_line(x, y).r_squared;
  const auto c = fit_legendre3(x, y);
  s.sagitta = 1.5 * c[2];  // P2(0) − P2(±1) = −1.5: chord midpoint minus profile midpoint, sign: + = sagging
  s.s_amplitude = c[3];
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  s.length = *hi - *lo;
  s.flat = std::abs(s.sagitta) <= opt.max_bow_ratio * s.length && std::abs(s.s_amplitude) <= opt.max_s_ratio * s.length &&
           s.r_squared >= opt.min_r_squared;
  return s;
}

}  // namespace granum
