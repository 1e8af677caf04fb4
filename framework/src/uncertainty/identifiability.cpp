// Identifiability report: profile likelihoods, local sensitivities, Fisher information and the expected shrink
// of the posterior by each declared candidate experiment (preposterior analysis by importance reweighting).
#include "granum/uncertainty/identifiability.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "granum/study/random.hpp"

namespace granum::uncertainty {

namespace {

ProfileLikelihood profile(const CalibrationProblem& pb, const PosteriorResult& post, int j, int points, double level) {
  ProfileLikelihood p;
  const Parameter& par = pb.parameters[static_cast<std::size_t>(j)];
  const int d = pb.dims();
  const Eigen::VectorXd lo = pb.lower(), hi = pb.upper();
  std::vector<bool> free(static_cast<std::size_t>(d), true);
  free[static_cast<std::size_t>(j)] = false;
  auto ll = [&](const Eigen::VectorXd& t) { return pb.in_box(t) ? pb.log_likelihood(t) : -INFINITY; };
  const int n = std::max(3, points);
  for (int i = 0; i < n; ++i) p.values.push_back(par.lower + (par.upper - par.lower) * i / (n - 1));
  std::vector<double> best(static_cast<std::size_t>(n), -INFINITY);
  const double half_bin = 0.5 * (par.upper - par.lower) / (n - 1);
  // Two continuation sweeps (up and down), each also started from the best posterior draw in the bin: the
  // profile of a curved ridge is then followed without a global optimiser.
  for (int dir : {1, -1}) {
    Eigen::VectorXd x = post.map;
    for (int s = 0; s < n; ++s) {
      const int i = dir > 0 ? s : n - 1 - s;
      std::vector<Eigen::VectorXd> starts{x};
      long ib = -1;
      double lb = -INFINITY;
      for (long r = 0; r < post.samples.rows(); ++r)
        if (std::abs(post.samples(r, j) - p.values[static_cast<std::size_t>(i)]) <= half_bin && post.log_posterior(r) > lb) {
          lb = post.log_posterior(r);
          ib = r;
        }
      if (ib >= 0) starts.push_back(post.samples.row(ib).transpose());
      for (auto st : starts) {
        st(j) = p.values[static_cast<std::size_t>(i)];
        const Eigen::VectorXd opt = d > 1 ? maximize_in_box(ll, st, lo, hi, free, 1e-6) : st;
        const double v = ll(opt);
        if (v > best[static_cast<std::size_t>(i)]) { best[static_cast<std::size_t>(i)] = v; x = opt; }
      }
    }
  }
  double lmax = ll(post.map);
  for (double b : best) lmax = std::max(lmax, b);
  p.threshold = study::chi2_quantile(level, 1.0);
  for (double b : best) p.deviance.push_back(std::max(0.0, 2 * (lmax - b)));
  // Interval: from the first to the last node under the threshold, crossings interpolated linearly.
  int first = -1, last = -1;
  for (int i = 0; i < n; ++i)
    if (p.deviance[static_cast<std::size_t>(i)] <= p.threshold) { if (first < 0) first = i; last = i; }
  if (first < 0) {  // the grid misses a very narrow interval: take the best node
    first = last = static_cast<int>(std::min_element(p.deviance.begin(), p.deviance.end()) - p.deviance.begin());
  }
  auto cross = [&](int a, int b) {  // a above the threshold, b below
    const double da = p.deviance[static_cast<std::size_t>(a)], db = p.deviance[static_cast<std::size_t>(b)];
    const double t = da > db ? (da - p.threshold) / (da - db) : 0.0;
    return p.values[static_cast<std::size_t>(a)] + t * (p.values[static_cast<std::size_t>(b)] - p.values[static_cast<std::size_t>(a)]);
  };
  p.bounded_below = first > 0;
  p.bounded_above = last < n - 1;
  p.low = p.bounded_below ? cross(first - 1, first) : par.lower;
  p.high = p.bounded_above ? cross(last + 1, last) : par.upper;
  if (p.bounded_below && p.bounded_above) p.verdict = "identified";
  else if (p.bounded_below) p.verdict = "bounded below only";
  else if (p.bounded_above) p.verdict = "bounded above only";
  else p.verdict = "flat: not identified";
  return p;
}

// d f_term / d theta in prior-sd units per unit of noise, at theta.
Eigen::VectorXd scaled_gradient(const CalibrationProblem& pb, const LikelihoodTerm& t, const Eigen::VectorXd& theta) {
  const int d = pb.dims();
  Eigen::VectorXd g(d);
  double scale = 0, df = 0;
  t.noise(theta, scale, df);
  for (int j = 0; j < d; ++j) {
    const double h = 1e-6 * (pb.parameters[j].upper - pb.parameters[j].lower);
    Eigen::VectorXd a = theta, b = theta;
    a(j) += h;
    b(j) -= h;
    g(j) = (t.predict(a) - t.predict(b)) / (2 * h) * pb.parameters[j].prior_sd() / scale;
  }
  return g;
}

double log_det(const Eigen::MatrixXd& c) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c);
  double s = 0;
  for (long i = 0; i < es.eigenvalues().size(); ++i) s += std::log(std::max(es.eigenvalues()(i), 1e-300));
  return s;
}

CandidateShrink candidate_shrink(const CalibrationProblem& pb, const PosteriorResult& post, const CandidateExperiment& c,
                                 const IdentifiabilityOptions& o, std::mt19937_64& rng) {
  CandidateShrink cs;
  cs.name = c.name;
  const int d = pb.dims();
  const long total = post.samples.rows();
  const long n = std::min<long>(total, o.reweight_draws);
  Eigen::MatrixXd draws(n, d);
  for (long i = 0; i < n; ++i) draws.row(i) = post.samples.row(i * total / n);
  LikelihoodTerm term;
  term.name = c.name;
  term.surrogate = c.surrogate;
  term.parameter = c.parameter;
  term.fixed = c.fixed;
  term.data.n = c.replicates;
  term.data.sd = c.noise_sd;
  term.data.known_sd = true;
  Eigen::VectorXd pred(n), scale(n), df(n);
  for (long i = 0; i < n; ++i) {
    pred(i) = term.predict(draws.row(i).transpose());
    term.noise(draws.row(i).transpose(), scale(i), df(i));
  }
  const Eigen::RowVectorXd m0 = draws.colwise().mean();
  const Eigen::MatrixXd c0 = (draws.rowwise() - m0).transpose() * (draws.rowwise() - m0) / static_cast<double>(n - 1);
  const double ld0 = log_det(c0);
  std::vector<double> shrink(static_cast<std::size_t>(d), 0.0);
  double vol = 0;
  cs.min_weight_ess = static_cast<double>(n);
  for (int s = 0; s < o.outcomes; ++s) {
    // An outcome the candidate could give if the truth were a posterior draw (the preposterior predictive).
    const long k = static_cast<long>(study::uniform_below(rng, static_cast<std::uint64_t>(n)));
    double u1 = 0;
    do { u1 = study::uniform01(rng); } while (u1 <= 0);
    const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * study::uniform01(rng));
    const double y = pred(k) + scale(k) * z;
    Eigen::VectorXd lw(n);
    for (long i = 0; i < n; ++i) lw(i) = log_student_t(y - pred(i), scale(i), df(i));
    const Eigen::VectorXd w = (lw.array() - lw.maxCoeff()).exp().matrix() / (lw.array() - lw.maxCoeff()).exp().sum();
    cs.min_weight_ess = std::min(cs.min_weight_ess, 1.0 / w.squaredNorm());
    const Eigen::RowVectorXd m = w.transpose() * draws;
    const Eigen::MatrixXd cen = draws.rowwise() - m;
    const Eigen::MatrixXd cw = cen.transpose() * w.asDiagonal() * cen / std::max(1e-12, 1.0 - w.squaredNorm());
    for (int j = 0; j < d; ++j) shrink[static_cast<std::size_t>(j)] += std::sqrt(cw(j, j) / c0(j, j)) / o.outcomes;
    vol += std::exp((log_det(cw) - ld0) / (2.0 * d)) / o.outcomes;
  }
  cs.sd_shrink = shrink;
  for (int j = 0; j < d; ++j)
    cs.sd_ratio.push_back(shrink[static_cast<std::size_t>(j)] * post.parameters[static_cast<std::size_t>(j)].sd_ratio);
  cs.volume_shrink = vol;
  return cs;
}

}  // namespace

std::string combination_text(const Eigen::VectorXd& v0, const std::vector<std::string>& names) {
  Eigen::VectorXd v = v0;
  long imax = 0;
  v.cwiseAbs().maxCoeff(&imax);
  if (v(imax) < 0) v = -v;
  std::string s;
  for (long j = 0; j < v.size(); ++j) {
    if (std::abs(v(j)) < 0.005) continue;
    s += s.empty() ? fmt::format("{:.3f} {}", v(j), names[static_cast<std::size_t>(j)])
                   : fmt::format(" {} {:.3f} {}", v(j) < 0 ? "-" : "+", std::abs(v(j)), names[static_cast<std::size_t>(j)]);
  }
  return s;
}

IdentifiabilityReport identifiability_report(const CalibrationProblem& pb, const PosteriorResult& post,
                                             const std::vector<CandidateExperiment>& candidates,
                                             const IdentifiabilityOptions& o) {
  IdentifiabilityReport rep;
  const int d = pb.dims();
  Eigen::MatrixXd fisher = Eigen::MatrixXd::Zero(d, d);
  for (const auto& t : pb.terms) {
    const Eigen::VectorXd g = scaled_gradient(pb, t, post.map);
    fisher += g * g.transpose();
  }
  double smax = 0;
  for (int j = 0; j < d; ++j) smax = std::max(smax, std::sqrt(fisher(j, j)));
  for (int j = 0; j < d; ++j) {
    ParameterIdentifiability p;
    p.name = pb.parameters[static_cast<std::size_t>(j)].name;
    p.sd_ratio = post.parameters[static_cast<std::size_t>(j)].sd_ratio;
    p.sensitivity = std::sqrt(fisher(j, j));
    p.sensitivity_ratio = smax > 0 ? p.sensitivity / smax : 0.0;
    p.profile = profile(pb, post, j, o.profile_points, o.level);
    p.identified = p.profile.verdict == "identified";
    rep.parameters.push_back(p);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> fe(fisher);
  rep.fisher_eigenvalues = fe.eigenvalues().reverse();
  rep.fisher_eigenvectors = fe.eigenvectors().rowwise().reverse();
  rep.identified_combination = rep.fisher_eigenvectors.col(0);
  const Eigen::VectorXd sds = pb.prior_sds();
  const Eigen::MatrixXd cs = sds.cwiseInverse().asDiagonal() * post.covariance * sds.cwiseInverse().asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pe(cs);
  rep.ridge_direction = pe.eigenvectors().col(d - 1);
  rep.ridge_variance_fraction = pe.eigenvalues()(d - 1) / std::max(1e-300, cs.trace());
  std::mt19937_64 rng(o.seed ^ 0x2545f4914f6cdd1dULL);
  double best = 2;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    rep.candidates.push_back(candidate_shrink(pb, post, candidates[c], o, rng));
    if (rep.candidates.back().volume_shrink < best) {
      best = rep.candidates.back().volume_shrink;
      rep.best_candidate = static_cast<int>(c);
    }
  }
  return rep;
}

}  // namespace granum::uncertainty
