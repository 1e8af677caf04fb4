// Froude number and regime windows (docs/physics.md §5.2) and the surface-shape indicator.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "granum/analysis/regime.hpp"

using namespace granum;

TEST_CASE("Froude number of the paper's drum is in the rolling window", "[regime]") {
  const Real omega = rpm_to_rad_per_s(5);
  CHECK(omega == Approx(0.5236).epsilon(1e-4));
  const Real fr = froude_number(omega, 0.075);
  CHECK(fr == Approx(2.1e-3).epsilon(0.01));  // 0.5236² · 0.075 / 9.81 = 2.096e-3
  CHECK(nominal_regime(fr) == DrumRegime::Rolling);
  const auto c = compatible_regimes(fr);
  CHECK(std::find(c.begin(), c.end(), DrumRegime::Rolling) != c.end());
  CHECK(std::find(c.begin(), c.end(), DrumRegime::Cascading) != c.end());
  CHECK(regime_name(nominal_regime(fr)) == "rolling");
  CHECK(nominal_regime(1e-6) == DrumRegime::SlippingOrSurging);
  CHECK(nominal_regime(5e-4) == DrumRegime::Slumping);
  CHECK(nominal_regime(0.05) == DrumRegime::Cascading);
  CHECK(nominal_regime(0.5) == DrumRegime::Cataracting);
  CHECK(nominal_regime(2.0) == DrumRegime::Centrifuging);
}

TEST_CASE("surface shape: flat vs bowed vs S-shaped profiles", "[regime]") {
  auto profile = [](auto f) {
    std::vector<ProfilePoint> p;
    for (int i = 0; i <= 100; ++i) {
      const Real x = -0.06 + 0.12 * i / 100.0;
      p.push_back({x, f(x), 5, true});
    }
    return p;
  };
  const Real m = std::tan(36 / kDegPerRad);
  const SurfaceShape flat = classify_surface(profile([&](Real x) { return m * x; }));
  CHECK(flat.flat);
  CHECK(flat.r_squared == Approx(1.0));
  CHECK(std::abs(flat.sagitta) < 1e-9);
  // Bow: y = m x + k x² has sagitta k (0.06)² at the ends vs the middle: 1.5 a2 = k · 0.06².
  const Real k = 3.0;
  const SurfaceShape bowed = classify_surface(profile([&](Real x) { return m * x + k * x * x; }));
  CHECK(bowed.sagitta == Approx(k * 0.06 * 0.06).epsilon(1e-6));
  CHECK_FALSE(bowed.flat);
  // S (kidney) shape of a cascading bed: y = m x + A sin(π x / 0.06).
  const SurfaceShape s = classify_surface(profile([&](Real x) { return m * x - 0.008 * std::sin(kPi * x / 0.06); }));
  CHECK(std::abs(s.s_amplitude) > 0.02 * s.length);
  CHECK_FALSE(s.flat);
}

namespace {

// A bed of jittered hexagonal layers (sphere radius r) in a drum of radius R and length `len`, filled below the
// drum-local surface y = surface(x); drum-local (x, y, s) → world through the frame's cross-section axes.
template <class Surface>
std::pair<std::vector<Vec3>, std::vector<Real>> drum_bed(const DrumFrame& f, Real r, Real jitter, Surface surface,
                                                        unsigned seed = 7) {
  const CrossSectionAxes ax = cross_section_axes(f);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<Vec3> c;
  std::vector<Real> rad;
  const Real spacing = 2 * r, row = spacing * std::sqrt(3.0) / 2;
  int layer = 0;
  for (Real s = r; s <= f.length - r; s += spacing, ++layer) {
    int irow = 0;
    for (Real y = -f.radius; y <= f.radius; y += row, ++irow) {
      const Real shift = (irow % 2) * r + (layer % 2) * r * 0.5;
      for (Real x = -f.radius + shift; x <= f.radius; x += spacing) {
        const Real xj = x + jitter * u(rng), yj = y + jitter * u(rng), sj = s + 0.5 * jitter * u(rng);
        if (std::hypot(xj, yj) > f.radius - r || yj > surface(xj) - r) continue;
        c.push_back(f.base_centre + xj * ax.x + yj * ax.y + sj * ax.a);
        rad.push_back(r * (1 + 0.05 * u(rng)));
      }
    }
  }
  return {c, rad};
}

// The demo drum of examples/wheat_drum/demo.toml: 60 mm × 16 mm, axis horizontal; spheres of the wheat clumps' mean
// size (r ≈ 1.35 mm), so the drum is only ~22 sphere diameters across.
DrumFrame small_drum() {
  return drum_frame_from_plate_angle(90, 0.030, 0.016, Vec3(0.002, -0.01, 0.05), Vec3(0, 0, -9.81), Vec3(0, 1, 0));
}

}  // namespace

TEST_CASE("Froude classification of the demo drum's speeds", "[regime]") {
  const Real R = 0.030;
  const Real fr12 = froude_number(rpm_to_rad_per_s(12), R);  // the demo: the paper's shell speed
  CHECK(fr12 == Approx(4.83e-3).epsilon(0.01));
  CHECK(nominal_regime(fr12) == DrumRegime::Rolling);
  CHECK(nominal_regime(froude_number(rpm_to_rad_per_s(40), R)) == DrumRegime::Cascading);    // Fr = 0.054
  CHECK(nominal_regime(froude_number(rpm_to_rad_per_s(80), R)) == DrumRegime::Cataracting);  // Fr = 0.21
  CHECK(nominal_regime(froude_number(rpm_to_rad_per_s(200), R)) == DrumRegime::Centrifuging);
  // Window edges: rolling is [1e-4, 1e-2); the windows overlap, the nominal regime is the slowest one.
  CHECK(nominal_regime(9.9e-3) == DrumRegime::Rolling);
  CHECK(nominal_regime(1.01e-2) == DrumRegime::Cascading);
  const auto c = compatible_regimes(5e-4);
  CHECK(std::find(c.begin(), c.end(), DrumRegime::Slumping) != c.end());
  CHECK(std::find(c.begin(), c.end(), DrumRegime::Rolling) != c.end());
  CHECK(std::find(c.begin(), c.end(), DrumRegime::Cascading) == c.end());
}

TEST_CASE("flat inclined bed in a small drum is rolling (the untrimmed profile alone would call it curved)", "[regime]") {
  const DrumFrame f = small_drum();
  const Real r = 1.35e-3;
  const Real angle = GENERATE(30.0, 40.0);
  const Real m = std::tan(angle / kDegPerRad);
  const auto [c, rad] = drum_bed(f, r, 0.3 * r, [&](Real x) { return m * x; });
  const SurfaceShape s = classify_drum_surface(c, rad, f);
  INFO("angle " << angle << ": bow " << s.sagitta << " S " << s.s_amplitude << " rms " << s.rms_residual << " tol "
                << s.s_tolerance << " R2 " << s.r_squared << " points " << s.points << " length " << s.length);
  CHECK(s.flat);
  CHECK(surface_regime(s) == DrumRegime::Rolling);
  CHECK(s.points >= 15);
  CHECK(s.s_tolerance == Approx(2 * r).epsilon(0.05));  // the roughness default: the mean sphere diameter
  // Every kept point lies inside the shell band (2 r_max from the shell).
  CHECK(s.length < 2 * (f.radius - 2 * r) + 1e-9);
  // The false alarm this fixes: the whole profile with the pure 2 % ratios (no shell band, no grain roughness) bends
  // where the envelope follows the shell and is called curved, though the bed is a plane.
  AorOptions o;
  o.slab_thickness = 4 * r * 1.05;
  o.slab_start = 0.5 * (f.length - o.slab_thickness);
  o.trim_fraction = 0;
  const SurfaceShape old = classify_surface(measure_angle_of_repose(c, rad, f, o).profile);
  INFO("old check: bow/length " << old.sagitta / old.length << ", S/length " << old.s_amplitude / old.length);
  CHECK_FALSE(old.flat);
}

TEST_CASE("S-shaped (kidney) bed in a small drum is cascading", "[regime]") {
  const DrumFrame f = small_drum();
  const Real r = 1.35e-3;
  const Real m = std::tan(40 / kDegPerRad);
  // Kidney surface of a cascading bed: flatter at the shoulder and the toe, steeper in the middle (amplitude
  // 2.5 sphere diameters).
  const Real a = 5 * r;
  const auto [c, rad] = drum_bed(f, r, 0.3 * r, [&](Real x) { return m * x - a * std::sin(kPi * x / 0.024); });
  const SurfaceShape s = classify_drum_surface(c, rad, f);
  INFO("bow " << s.sagitta << " S " << s.s_amplitude << " tol " << s.s_tolerance << " rms " << s.rms_residual);
  CHECK(s.s_shaped);
  CHECK_FALSE(s.flat);
  CHECK(surface_regime(s) == DrumRegime::Cascading);
}

TEST_CASE("stepped surface is scattered: not rolling", "[regime]") {
  const DrumFrame f = small_drum();
  const Real r = 1.35e-3;
  const Real m = std::tan(45 / kDegPerRad);
  // Terraces of 12 mm: steps of about 4 sphere diameters, as the surface of the cataracting demo drum (80 rpm)
  // shows: no bow or S, but a scatter about the line beyond the grain roughness.
  const auto [c, rad] = drum_bed(f, r, 0.3 * r, [&](Real x) { return m * 0.012 * std::round(x / 0.012); });
  const SurfaceShape s = classify_drum_surface(c, rad, f);
  INFO("rms " << s.rms_residual << " bow " << s.sagitta << " S " << s.s_amplitude);
  CHECK(s.scattered);
  CHECK_FALSE(s.flat);
  CHECK(surface_regime(s) != DrumRegime::Rolling);
}

TEST_CASE("surface shape: grain roughness and shell band options", "[regime]") {
  // A straight profile with a ±0.6 mm zig-zag (grain roughness) over 40 mm: pure ratios call it scattered at
  // min_r_squared 0.999, the roughness allowance does not; a bow of 3 mm exceeds both the ratio and a 2.7 mm roughness.
  std::vector<ProfilePoint> p;
  for (int i = 0; i <= 30; ++i) {
    const Real x = -0.02 + 0.04 * i / 30.0;
    p.push_back({x, 0.8 * x + ((i % 2) ? 0.6e-3 : -0.6e-3), 5, false});
  }
  SurfaceShapeOptions o;
  o.min_r_squared = 0.999;
  CHECK(classify_surface(p, o).scattered);
  o.min_r_squared = 0;
  o.roughness = 2.7e-3;
  const SurfaceShape s = classify_surface(p, o);
  CHECK(s.flat);
  CHECK(s.rms_residual == Approx(0.6e-3).epsilon(0.02));
  CHECK(s.bow_tolerance == Approx(2.7e-3));
  std::vector<ProfilePoint> bowed = p;
  for (auto& q : bowed) q.y += 3e-3 * (1 - (q.x / 0.02) * (q.x / 0.02));  // hump of 3 mm in the middle
  const SurfaceShape b = classify_surface(bowed, o);
  CHECK(b.bowed);
  CHECK(b.sagitta == Approx(-3e-3).epsilon(0.05));  // humped = negative sagitta
  // Shell band: points beyond drum_radius − shell_band are not used.
  o.drum_radius = 0.025;
  o.shell_band = 0.005;
  const SurfaceShape t = classify_surface(p, o);
  CHECK(t.points < p.size());
  CHECK(t.length < 2 * 0.02 / std::sqrt(1 + 0.8 * 0.8) + 1e-4);  // only |(x, 0.8 x)| <= 0.02 m kept
}

#include "granum/analysis/sample_statistics.hpp"

TEST_CASE("sample statistics of four AOR pictures", "[stats]") {
  const std::vector<Real> v{36.0, 37.0, 35.0, 36.4};
  const SampleStatistics s = sample_statistics(v);
  CHECK(s.n == 4);
  CHECK(s.mean == Approx(36.1));
  CHECK(s.stddev == Approx(std::sqrt((0.01 + 0.81 + 1.21 + 0.09) / 3)));
  CHECK(s.min == 35.0);
  CHECK(s.max == 37.0);
  CHECK(sample_statistics(std::vector<Real>{}).n == 0);
  CHECK(sample_statistics(std::vector<Real>{2.0}).stddev == 0.0);
}
