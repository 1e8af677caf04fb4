// Posterior sampling and marginal summaries of a calibration problem.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/uncertainty/posterior.hpp"
#include "granum/study/random.hpp"

namespace granum::uncertainty {

double sample_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return sorted_quantile(v, q);
}

double sorted_quantile(const std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v.back();
}

Eigen::VectorXd maximize_in_box(const std::function<double(const Eigen::VectorXd&)>& f, Eigen::VectorXd x,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                const std::vector<bool>& free, double tolerance) {
  const long d = x.size();
  Eigen::VectorXd step = 0.1 * (upper - lower);
  double fx = f(x);
  Eigen::VectorXd y(d);  // the trial point, reused (no allocation per trial)
  for (int iter = 0; iter < 20000; ++iter) {
    bool improved = false;
    for (long j = 0; j < d; ++j) {
      if (!free[static_cast<std::size_t>(j)]) continue;
      for (double sgn : {1.0, -1.0}) {
        y = x;
        y(j) = std::clamp(x(j) + sgn * step(j), lower(j), upper(j));
        if (y(j) == x(j)) continue;
        const double fy = f(y);
        if (fy > fx) { x = y; fx = fy; improved = true; step(j) *= 2.0; break; }
      }
    }
    if (!improved) {
      step *= 0.5;
      bool done = true;
      for (long j = 0; j < d; ++j)
        if (free[static_cast<std::size_t>(j)] && step(j) > tolerance * (upper(j) - lower(j))) done = false;
      if (done) break;
    }
  }
  return x;
}

namespace {

// One draw from a parameter's prior (truncated normal by rejection; uniform fallback if the box is far out in
// the normal's tail).
double prior_draw(const Parameter& p, std::mt19937_64& rng) {
  if (p.prior == PriorKind::Normal) {
    for (int k = 0; k < 200; ++k) {
      double u1 = 0;
      do { u1 = study::uniform01(rng); } while (u1 <= 0);
      const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * study::uniform01(rng));
      const double x = p.mean + p.sd * z;
      if (x >= p.lower && x <= p.upper) return x;
    }
  }
  return p.lower + (p.upper - p.lower) * study::uniform01(rng);
}

}  // namespace

PosteriorResult sample_posterior(const CalibrationProblem& problem, const PosteriorOptions& o) {
  const int d = problem.dims();
  if (d < 1) throw std::invalid_argument("posterior: no parameters");
  if (problem.terms.empty()) throw std::invalid_argument("posterior: no measured condition (likelihood term)");
  for (const auto& p : problem.parameters)
    if (!(p.upper > p.lower)) throw std::invalid_argument(fmt::format("posterior: empty range for '{}'", p.name));
  auto logp = [&](const Eigen::VectorXd& t) { return problem.log_posterior(t); };

  // Starts: each chain from the best of several prior draws, so chains begin dispersed over the prior but not
  // in a region of negligible density.
  std::mt19937_64 rng(o.mcmc.seed ^ 0x5deece66dULL);
  std::vector<Eigen::VectorXd> starts;
  for (int c = 0; c < o.mcmc.chains; ++c) {
    Eigen::VectorXd best(d);
    double best_lp = -INFINITY;
    for (int k = 0; k < std::max(1, o.start_candidates); ++k) {
      Eigen::VectorXd t(d);
      for (int j = 0; j < d; ++j) t(j) = prior_draw(problem.parameters[j], rng);
      const double lp = logp(t);
      if (lp > best_lp) { best_lp = lp; best = t; }
    }
    if (!std::isfinite(best_lp))
      throw std::invalid_argument("posterior: zero density at every start point (data far outside the surrogate's reach?)");
    starts.push_back(best);
  }
  PosteriorResult r;
  r.names = problem.names();
  r.level = o.level;
  r.mcmc = adaptive_metropolis(logp, starts, 0.05 * problem.prior_sds(), o.mcmc);
  r.samples = r.mcmc.pooled();
  r.log_posterior = r.mcmc.pooled_log_density();

  // MAP: the best draw, polished by compass search.
  long ibest = 0;
  r.log_posterior.maxCoeff(&ibest);
  r.map = maximize_in_box(logp, r.samples.row(ibest).transpose(), problem.lower(), problem.upper(),
                          std::vector<bool>(static_cast<std::size_t>(d), true));
  r.map_log_posterior = logp(r.map);

  const long n = r.samples.rows();
  const Eigen::RowVectorXd mean = r.samples.colwise().mean();
  const Eigen::MatrixXd centred = r.samples.rowwise() - mean;
  r.covariance = centred.transpose() * centred / static_cast<double>(n - 1);
  r.correlation = r.covariance;
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) {
      const double s = std::sqrt(r.covariance(i, i) * r.covariance(j, j));
      r.correlation(i, j) = s > 0 ? r.covariance(i, j) / s : (i == j ? 1.0 : 0.0);
    }
  const double tail = 0.5 * (1 - o.level);
  for (int j = 0; j < d; ++j) {
    ParameterSummary s;
    s.name = r.names[j];
    std::vector<double> col(r.samples.col(j).data(), r.samples.col(j).data() + n);
    std::sort(col.begin(), col.end());
    s.mean = mean(j);
    s.sd = std::sqrt(r.covariance(j, j));
    s.median = sorted_quantile(col, 0.5);
    s.low = sorted_quantile(col, tail);
    s.high = sorted_quantile(col, 1 - tail);
    s.prior_sd = problem.parameters[j].prior_sd();
    s.sd_ratio = s.sd / s.prior_sd;
    s.map = r.map(j);
    s.rhat = r.mcmc.rhat(j);
    s.ess = r.mcmc.ess(j);
    if (!(s.rhat < 1.01))
      r.warnings.push_back(fmt::format("{}: split R-hat {:.3f} > 1.01: chains disagree; run more --iterations", s.name, s.rhat));
    if (!(s.ess >= 400))
      r.warnings.push_back(fmt::format("{}: effective sample size {:.0f} < 400: intervals are rough; run more --iterations", s.name, s.ess));
    r.parameters.push_back(s);
  }
  if (o.hdr && d >= 2 && o.fx != o.fy && o.fx >= 0 && o.fy >= 0 && o.fx < d && o.fy < d)
    r.hdr = hdr_grid(problem, r.samples, o.fx, o.fy, o.grid, o.level);
  return r;
}

}  // namespace granum::uncertainty
