// Froude number and regime windows (PHYSICS.md §5.2) and the surface-shape indicator.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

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
