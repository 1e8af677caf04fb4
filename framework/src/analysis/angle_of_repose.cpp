// AOR measurement: slab selection, projection, free-surface envelope, trimming, line fit (see the header).
#include "granum/analysis/angle_of_repose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/analysis/line_fit.hpp"

namespace granum {

namespace {
std::string fmt_count(const char* what, std::size_t in_band, std::size_t dense) {
  return fmt::format("{} ({} of {} profile points lay in the shell band)", what, in_band, dense);
}
}  // namespace

CrossSectionAxes cross_section_axes(const DrumFrame& f) {
  if (!(f.axis.norm() > 0) || !(f.gravity.norm() > 0))
    throw std::invalid_argument("drum frame: axis and gravity must be non-zero");
  CrossSectionAxes ax;
  ax.a = f.axis.normalized();
  const Vec3 g_perp = f.gravity - f.gravity.dot(ax.a) * ax.a;
  if (g_perp.norm() < 1e-9 * f.gravity.norm())
    throw std::invalid_argument("drum frame: the drum axis is vertical; the cross-section has no 'up' direction");
  ax.y = -g_perp.normalized();
  ax.x = ax.y.cross(ax.a);  // = (a × g)/|a × g|: horizontal and in the plane
  return ax;
}

DrumFrame drum_frame_from_plate_angle(Real alpha_deg, Real radius, Real length, const Vec3& base_centre,
                                      const Vec3& gravity, const Vec3& horizontal) {
  const Vec3 up = -gravity.normalized();
  const Vec3 h = (horizontal - horizontal.dot(up) * up);
  if (!(h.norm() > 1e-12)) throw std::invalid_argument("drum frame: 'horizontal' must not be parallel to gravity");
  const Real elevation = (90.0 - alpha_deg) / kDegPerRad;  // α = 90° → axis horizontal; α = 45° → raised 45°
  DrumFrame f;
  f.axis = (std::cos(elevation) * h.normalized() + std::sin(elevation) * up).normalized();
  f.base_centre = base_centre;
  f.gravity = gravity;
  f.radius = radius;
  f.length = length;
  return f;
}

AorResult measure_angle_of_repose(std::span<const Vec3> centres, std::span<const Real> radii, const DrumFrame& frame,
                                  const AorOptions& opt) {
  if (centres.size() != radii.size()) throw std::invalid_argument("measure_angle_of_repose: size mismatch");
  AorResult res;
  res.axes = cross_section_axes(frame);
  const CrossSectionAxes& ax = res.axes;
  if (centres.empty()) {
    res.message = "no particles";
    return res;
  }
  const Real r_max = *std::max_element(radii.begin(), radii.end());
  const Real thickness = opt.slab_thickness > 0 ? opt.slab_thickness : 4 * r_max;

  // 1. Slab next to the chosen wall, projected onto the cross-section plane.
  Real r_sum = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3 d = centres[i] - frame.base_centre;
    const Real s = d.dot(ax.a);
    if (s < opt.slab_start || s > opt.slab_start + thickness) continue;
    res.slab.push_back({d.dot(ax.x), d.dot(ax.y), radii[i]});
    r_sum += radii[i];
  }
  res.particles_in_slab = res.slab.size();
  if (res.slab.size() < 3) {
    res.message = "fewer than 3 particles in the slab";
    return res;
  }
  const Real bin = opt.bin_width > 0 ? opt.bin_width : r_sum / static_cast<Real>(res.slab.size());

  // 2. Upper envelope of the discs at each bin centre.
  Real xmin = std::numeric_limits<Real>::infinity(), xmax = -xmin;
  for (const ProjectedDisc& d : res.slab) {
    xmin = std::min(xmin, d.x - d.r);
    xmax = std::max(xmax, d.x + d.r);
  }
  const std::size_t nb = static_cast<std::size_t>(std::ceil((xmax - xmin) / bin)) + 1;
  std::vector<Real> top(nb, -std::numeric_limits<Real>::infinity());
  std::vector<std::size_t> cover(nb, 0);
  for (const ProjectedDisc& d : res.slab) {
    const long b0 = std::max<long>(0, static_cast<long>(std::ceil((d.x - d.r - xmin) / bin - 0.5)));
    const long b1 = std::min<long>(static_cast<long>(nb) - 1, static_cast<long>(std::floor((d.x + d.r - xmin) / bin - 0.5)));
    for (long b = b0; b <= b1; ++b) {
      const Real xb = xmin + (static_cast<Real>(b) + 0.5) * bin;
      const Real q = d.r * d.r - (xb - d.x) * (xb - d.x);
      if (q < 0) continue;
      top[b] = std::max(top[b], d.y + std::sqrt(q));
      ++cover[b];
    }
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (cover[b] > 0) res.profile.push_back({xmin + (static_cast<Real>(b) + 0.5) * bin, top[b], cover[b], false, ProfilePoint::Drop::none});

  // 3. Keep bins with enough particles and outside the shell band, then trim each end of what is left.
  const Real band = frame.radius > 0 ? (opt.shell_band > 0 ? opt.shell_band : 2 * r_max) : 0;
  res.shell_band = band;
  std::vector<std::size_t> cand;
  std::size_t dense = 0, in_band = 0;
  for (std::size_t i = 0; i < res.profile.size(); ++i) {
    ProfilePoint& p = res.profile[i];
    if (p.count < opt.min_particles_per_bin) {
      p.drop = ProfilePoint::Drop::sparse;
      continue;
    }
    ++dense;
    if (band > 0 && std::hypot(p.x, p.y) > frame.radius - band) {
      p.drop = ProfilePoint::Drop::shell_band;
      ++in_band;
      continue;
    }
    cand.push_back(i);
  }
  res.shell_share = dense ? static_cast<Real>(in_band) / static_cast<Real>(dense) : 0;
  if (cand.size() < 3) {
    res.message = in_band > 0 ? fmt_count("fewer than 3 profile bins off the shell band", in_band, dense)
                              : std::string("fewer than 3 profile bins with enough particles");
    return res;
  }
  const Real x0 = res.profile[cand.front()].x, x1 = res.profile[cand.back()].x;
  const Real cut = std::clamp<Real>(opt.trim_fraction, 0, 0.49) * (x1 - x0);
  std::vector<std::size_t> used;
  for (std::size_t i : cand)
    if (res.profile[i].x >= x0 + cut && res.profile[i].x <= x1 - cut) used.push_back(i);
    else res.profile[i].drop = ProfilePoint::Drop::trimmed;

  // 4. Least squares, with optional rejection of stray points (a saltating particle above the bed).
  LineFit fit;
  for (int pass = 0; pass < 4; ++pass) {
    if (used.size() < 3) {
      res.message = "fewer than 3 profile points left after trimming";
      return res;
    }
    std::vector<Real> xs, ys;
    for (std::size_t i : used) {
      xs.push_back(res.profile[i].x);
      ys.push_back(res.profile[i].y);
    }
    fit = fit_line(xs, ys);
    if (!(opt.outlier_sigma > 0) || pass == 3 || !(fit.rms_residual > 0)) break;
    // Robust scale (1.4826 × median |residual|): a few stray points inflate the rms enough to hide themselves
    // from a plain k·rms test (masking), the median does not notice them.
    std::vector<Real> absres;
    for (std::size_t i : used) absres.push_back(std::abs(res.profile[i].y - (fit.slope * res.profile[i].x + fit.intercept)));
    std::vector<Real> sorted = absres;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const Real sigma = 1.4826 * sorted[sorted.size() / 2];
    if (!(sigma > 0)) break;
    std::vector<std::size_t> keep;
    for (std::size_t k = 0; k < used.size(); ++k)
      if (absres[k] <= opt.outlier_sigma * sigma) keep.push_back(used[k]);
      else res.profile[used[k]].drop = ProfilePoint::Drop::outlier;
    if (keep.size() == used.size()) break;
    used = std::move(keep);
  }
  for (std::size_t i : used) {
    res.profile[i].used = true;
    res.profile[i].drop = ProfilePoint::Drop::none;
  }
  res.points_used = used.size();
  res.fit_x_min = res.profile[used.front()].x;
  res.fit_x_max = res.profile[used.back()].x;
  res.slope = fit.slope;
  res.intercept = fit.intercept;
  res.r_squared = fit.r_squared;
  res.angle_deg = std::atan(std::abs(fit.slope)) * kDegPerRad;
  res.fitted = true;
  // 5. Does the fit measure the pile? Its points must span enough of the line's chord across the drum circle.
  const Real along = std::sqrt(1 + fit.slope * fit.slope);
  res.usable_chord = (res.fit_x_max - res.fit_x_min) * along;
  if (frame.radius > 0) {
    const Real d = std::abs(fit.intercept) / along;  // distance of the line from the drum centre
    res.chord_length = d < frame.radius ? 2 * std::sqrt(frame.radius * frame.radius - d * d) : 0;
    res.chord_fraction = res.chord_length > 0 ? res.usable_chord / res.chord_length : 0;
    if (opt.min_chord_fraction > 0 && res.chord_fraction < opt.min_chord_fraction) {
      res.message = fmt::format("the fitted points span {:.0f} % of the chord (< {:.0f} %): {:.0f} % of the profile "
                                "lay in the shell band",
                                100 * res.chord_fraction, 100 * opt.min_chord_fraction, 100 * res.shell_share);
      return res;
    }
  }
  res.ok = true;
  return res;
}

}  // namespace granum
