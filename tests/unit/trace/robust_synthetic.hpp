#pragma once
// Synthetic data for the robustness tests of the trace: the 13-run CCD of synthetic.hpp with run-level random
// effects (sub-samples of one run), noise whose sd depends on the factors, one gross outlier, a lurking covariate
// per run, and declared run ids or shared data rows.
#include <functional>
#include <random>

#include "synthetic.hpp"

namespace robust {

struct Spec {
  int replicates = 3;                                   // observations per run
  std::function<double(double, double)> mean = synth::quadratic;  // noise-free response at coded (a, b)
  std::function<double(double, double)> sd = [](double, double) { return 0.5; };  // observation noise sd
  double run_sd = 0;                                    // sd of a random effect shared by a run's observations
  std::function<double(double, double, std::mt19937_64&)> covariate;  // W of a run (coded a, b), optional
  double covariate_effect = 0;                          // the response moves by this per unit of W
  int outlier_run = -1;                                 // design point (0..12) whose first observation is shifted
  double outlier_shift = 0;
  bool run_ids = false;                                 // declare run ids (a seed column)
  bool rows = false;                                    // the observations of a run share a data row (wide columns)
};

inline granum::trace::TraceData generate(std::uint64_t seed, const Spec& s) {
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd c = synth::ccd_coded();
  std::vector<int> order(13);
  for (int i = 0; i < 13; ++i) order[static_cast<std::size_t>(i)] = i;
  for (int i = 12; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[rng() % static_cast<std::uint64_t>(i + 1)]);
  const int n = 13 * s.replicates;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n), run(n), w(n);
  std::vector<int> row(static_cast<std::size_t>(n));
  int k = 0;
  for (int r = 0; r < 13; ++r) {
    const int p = order[static_cast<std::size_t>(r)];
    const double a = c(p, 0), b = c(p, 1);
    const double wr = s.covariate ? s.covariate(a, b, rng) : 0.0;
    const double effect = s.run_sd > 0 ? s.run_sd * synth::gauss(rng) : 0.0;
    for (int j = 0; j < s.replicates; ++j, ++k) {
      x(k, 0) = 0.30 + 0.15 * a;
      x(k, 1) = 0.30 + 0.15 * b;
      y(k) = s.mean(a, b) + s.covariate_effect * wr + effect + s.sd(a, b) * synth::gauss(rng);
      if (p == s.outlier_run && j == 0) y(k) += s.outlier_shift;
      run(k) = r + 1;
      w(k) = wr;
      row[static_cast<std::size_t>(k)] = r + 2;  // data row of the run in a wide CSV (line 1 is the header)
    }
  }
  auto d = granum::trace::make_trace_data(x, y, {"A", "B"}, "aor_deg");
  d.run_order = run;
  if (s.covariate) d.covariates["W"] = w;
  if (s.rows) d.source_row = row;
  if (s.run_ids)
    for (int i = 0; i < n; ++i) d.run_id.push_back(1000 + static_cast<long>(run(i)));
  return d;
}

// Index of the observation shifted as the outlier (first observation of that design point's run).
inline int outlier_index(const granum::trace::TraceData& d, int design_point) {
  const Eigen::MatrixXd c = synth::ccd_coded();
  for (int i = 0; i < d.n(); ++i)
    if (std::abs(d.x(i, 0) - (0.30 + 0.15 * c(design_point, 0))) < 1e-12 &&
        std::abs(d.x(i, 1) - (0.30 + 0.15 * c(design_point, 1))) < 1e-12)
      return i;
  return -1;
}

}  // namespace robust
