#pragma once
// Synthetic "measured" data on the paper's 13-run CCD (4 factorial, 4 axial at coded ±2, 5 centre runs; factors
// A, B at actual 0.30 ± 0.15 per coded unit), several replicate observations per run, seeded Gaussian noise.
#include <cmath>
#include <functional>
#include <random>

#include <Eigen/Core>

#include "granum/trace/dataset.hpp"

namespace synth {

inline double gauss(std::mt19937_64& rng) {
  // Box-Muller on the raw 53-bit output: portable across standard libraries (std::normal_distribution is not).
  auto u = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * M_PI * u());
}

inline Eigen::MatrixXd ccd_coded() {
  Eigen::MatrixXd c(13, 2);
  c << -1, -1, 1, -1, -1, 1, 1, 1, -2, 0, 2, 0, 0, -2, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  return c;
}

// The paper's Eq. 15 coefficients (coded): 47.55 + 10.20 A + 3.28 B + 1.38 AB - 1.72 A2 - 1.58 B2.
inline double quadratic(double a, double b) {
  return 47.55 + 10.20 * a + 3.28 * b + 1.38 * a * b - 1.72 * a * a - 1.58 * b * b;
}

struct Generated {
  granum::trace::TraceData data;
};

// mean(a, b, run) gives the noise-free response of run `run` (0-based, in run order) at coded (a, b); noise(y)
// turns it into one observation. Runs are executed in a seeded random order (or in standard order when
// `randomise` is false); `replicates` observations per run.
inline granum::trace::TraceData generate(std::uint64_t seed, int replicates,
                                         const std::function<double(double, double, int)>& mean,
                                         const std::function<double(double, std::mt19937_64&)>& noisy,
                                         bool randomise = true) {
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd c = ccd_coded();
  std::vector<int> order(13);
  for (int i = 0; i < 13; ++i) order[static_cast<std::size_t>(i)] = i;
  if (randomise)
    for (int i = 12; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[rng() % static_cast<std::uint64_t>(i + 1)]);
  const int n = 13 * replicates;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n), run(n), cube(n);
  int k = 0;
  for (int r = 0; r < 13; ++r) {
    const int p = order[static_cast<std::size_t>(r)];
    for (int j = 0; j < replicates; ++j, ++k) {
      x(k, 0) = 0.30 + 0.15 * c(p, 0);
      x(k, 1) = 0.30 + 0.15 * c(p, 1);
      y(k) = noisy(mean(c(p, 0), c(p, 1), r), rng);
      run(k) = r + 1;
      cube(k) = x(k, 0) * x(k, 0) * x(k, 0);
    }
  }
  auto d = granum::trace::make_trace_data(x, y, {"A", "B"}, "aor_deg");
  d.run_order = run;
  d.covariates["A_cubed"] = cube;
  return d;
}

}  // namespace synth
