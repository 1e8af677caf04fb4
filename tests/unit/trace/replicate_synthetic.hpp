#pragma once
// Synthetic data in which every observation is its own run: the 13-run CCD of synthetic.hpp with `replicates`
// runs per design point, all runs in one seeded random order. An effect that changes from run to run (a drift in
// run order, a covariate measured per run) then varies between the replicates of one condition: it inflates the
// pure error instead of leaving lack of fit.
#include <functional>
#include <random>

#include "synthetic.hpp"

namespace replicate {

struct Spec {
  int replicates = 4;                                   // runs per design point
  double sigma = 0.5;                                   // observation noise sd
  std::function<double(double, double)> mean = synth::quadratic;  // noise-free response at coded (a, b)
  double drift_total = 0;                               // the response moves by this much from the first run to the last
  double covariate_effect = 0;                          // per unit of W; W ~ N(0, 1) per run, independent of the factors
};

inline granum::trace::TraceData generate(std::uint64_t seed, const Spec& s) {
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd c = synth::ccd_coded();
  const int n = 13 * s.replicates;
  std::vector<int> point(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) point[static_cast<std::size_t>(i)] = i % 13;
  for (int i = n - 1; i > 0; --i)
    std::swap(point[static_cast<std::size_t>(i)], point[rng() % static_cast<std::uint64_t>(i + 1)]);
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n), run(n), w(n);
  for (int k = 0; k < n; ++k) {
    const int p = point[static_cast<std::size_t>(k)];
    const double a = c(p, 0), b = c(p, 1);
    w(k) = synth::gauss(rng);
    x(k, 0) = 0.30 + 0.15 * a;
    x(k, 1) = 0.30 + 0.15 * b;
    const double drift = n > 1 ? s.drift_total * k / (n - 1) : 0.0;
    y(k) = s.mean(a, b) + drift + s.covariate_effect * w(k) + s.sigma * synth::gauss(rng);
    run(k) = k + 1;
  }
  auto d = granum::trace::make_trace_data(x, y, {"A", "B"}, "aor_deg");
  d.run_order = run;
  d.covariates["W"] = w;
  return d;
}

}  // namespace replicate
