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
  const bool band = opt.drum_radius > 0 && opt.shell_band > 0;
  const Real r_keep = opt.drum_radius - opt.shell_band;
  std::vector<Real> x, y;
  for (const ProfilePoint& p : profile)
    if (p.count >= min_count && (!band || std::hypot(p.x, p.y) <= r_keep)) {
      x.push_back(p.x);
      y.push_back(p.y);
    }
  if (x.size() < 4) throw std::invalid_argument("classify_surface: need at least 4 profile points");
  SurfaceShape s;
  s.points = x.size();
  const LineFit line = fit_line(x, y);
  s.r_squared = line.r_squared;
  s.rms_residual = line.rms_residual;
  const auto c = fit_legendre3(x, y);
  s.sagitta = 1.5 * c[2];  // P2(0) − P2(±1) = −1.5: chord midpoint minus profile midpoint, sign: + = sagging
  s.s_amplitude = c[3];
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  s.length = *hi - *lo;
  const Real rough = std::max<Real>(0, opt.roughness);
  s.bow_tolerance = std::max(opt.max_bow_ratio * s.length, rough);
  s.s_tolerance = std::max(opt.max_s_ratio * s.length, rough);
  s.bowed = std::abs(s.sagitta) > s.bow_tolerance;
  s.s_shaped = std::abs(s.s_amplitude) > s.s_tolerance;
  s.scattered = s.r_squared < opt.min_r_squared || (rough > 0 && s.rms_residual > opt.max_rms_roughness * rough);
  s.flat = !s.bowed && !s.s_shaped && !s.scattered;
  return s;
}

std::optional<DrumRegime> surface_regime(const SurfaceShape& s) {
  if (s.flat) return DrumRegime::Rolling;
  if (s.s_shaped) return DrumRegime::Cascading;
  return std::nullopt;
}

SurfaceShape classify_drum_surface(std::span<const Vec3> centres, std::span<const Real> radii, const DrumFrame& frame,
                                   SurfaceShapeOptions opt) {
  if (centres.empty() || centres.size() != radii.size())
    throw std::invalid_argument("classify_drum_surface: no particles (or sizes differ)");
  if (!(frame.length > 0) || !(frame.radius > 0))
    throw std::invalid_argument("classify_drum_surface: the drum frame needs its radius and length");
  const Real r_max = *std::max_element(radii.begin(), radii.end());
  AorOptions o;
  o.slab_thickness = 4 * r_max;
  o.slab_start = 0.5 * (frame.length - o.slab_thickness);
  o.trim_fraction = 0;
  const AorResult r = measure_angle_of_repose(centres, radii, frame, o);
  opt.drum_radius = frame.radius;
  if (!(opt.shell_band > 0)) opt.shell_band = 2 * r_max;
  if (!(opt.roughness > 0)) {
    Real sum = 0;
    for (const ProjectedDisc& d : r.slab) sum += d.r;
    opt.roughness = r.slab.empty() ? 0 : 2 * sum / static_cast<Real>(r.slab.size());
  }
  return classify_surface(r.profile, opt);
}

}  // namespace granum
