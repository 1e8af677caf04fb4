// Adaptive random-walk Metropolis, several chains (see posterior_mcmc.hpp for the method and its sources).
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "granum/uncertainty/posterior_mcmc.hpp"
#include "granum/study/random.hpp"

namespace granum::uncertainty {

namespace {

// Standard normal from the raw generator output (Box-Muller): std::normal_distribution differs between
// standard libraries, and a seeded posterior must be the same everywhere.
struct Normal01 {
  std::mt19937_64& rng;
  bool has_spare = false;
  double spare = 0;
  double operator()() {
    if (has_spare) { has_spare = false; return spare; }
    double u1 = 0;
    do { u1 = study::uniform01(rng); } while (u1 <= 0.0);
    const double u2 = study::uniform01(rng);
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare = r * std::sin(2 * M_PI * u2);
    has_spare = true;
    return r * std::cos(2 * M_PI * u2);
  }
};

// SplitMix64: decorrelates the per-chain seeds derived from one user seed.
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Running mean and covariance (Welford), reset at every adaptation window.
struct Welford {
  long n = 0;
  Eigen::VectorXd mean;
  Eigen::MatrixXd m2;
  explicit Welford(int d) : mean(Eigen::VectorXd::Zero(d)), m2(Eigen::MatrixXd::Zero(d, d)) {}
  void add(const Eigen::VectorXd& x) {
    ++n;
    const Eigen::VectorXd delta = x - mean;
    mean += delta / static_cast<double>(n);
    m2 += delta * (x - mean).transpose();
  }
  Eigen::MatrixXd cov() const { return m2 / static_cast<double>(n - 1); }
};

struct ChainOut {
  Eigen::MatrixXd draws;
  Eigen::VectorXd lp;
  long accepted = 0, proposed = 0;
};

// One chain's state, advanced in phases so that all chains can be compared at mid-warm-up.
struct Chain {
  const LogDensity& f;
  const McmcOptions& o;
  int warmup, d;
  Eigen::VectorXd scale0;
  std::mt19937_64 rng;
  Normal01 normal{rng};
  Eigen::VectorXd x;
  double lp = 0;
  Eigen::MatrixXd chol;
  double log_lambda = 0.0;
  long since_update = 0;
  Welford acc;
  std::vector<long> ends;
  std::size_t next_end = 0;
  ChainOut out;
  int kept = 0;
  double lp_sum = 0;  // sum of lp over the second quarter of the warm-up (outlier rule)
  long lp_count = 0;

  Chain(const LogDensity& f_, const McmcOptions& o_, int warmup_, const Eigen::VectorXd& start,
        const Eigen::VectorXd& s0, std::uint64_t seed)
      : f(f_), o(o_), warmup(warmup_), d(static_cast<int>(start.size())), scale0(s0), rng(seed), x(start),
        chol(s0.asDiagonal()), acc(static_cast<int>(start.size())) {
    lp = f(x);
    if (!std::isfinite(lp)) throw std::invalid_argument("MCMC: a start point has zero posterior density");
    // Adaptation windows of doubling length (like Stan's warm-up): each ends with a covariance update from its
    // own draws only, so the transient of the first iterations is forgotten. The covariance is last updated at
    // 80 % of the warm-up; the remaining warm-up tunes only the scale to the final covariance.
    const long cov_limit = (8L * warmup) / 10;
    for (long len = std::max(100, 20 * d), e = len; e < cov_limit; len *= 2, e += len) ends.push_back(e);
    if (!ends.empty() && cov_limit - ends.back() < (ends.size() > 1 ? ends.back() - ends[ends.size() - 2] : ends.back()) / 2)
      ends.pop_back();
    if (cov_limit > 0) ends.push_back(cov_limit);
    out.draws.resize((o.iterations - warmup) / o.thin, d);
    out.lp.resize((o.iterations - warmup) / o.thin);
  }

  void advance(int from, int to) {
    const double optimal = 2.38 * 2.38 / d;
    Eigen::VectorXd z(d), y(d);
    for (int it = from; it < to; ++it) {
      for (int j = 0; j < d; ++j) z(j) = normal();
      y = x + std::exp(log_lambda) * (chol * z);
      const double ly = f(y);
      const double log_alpha = std::isfinite(ly) ? std::min(0.0, ly - lp) : -INFINITY;
      const bool accept = std::log(std::max(study::uniform01(rng), 1e-300)) < log_alpha;
      if (accept) { x = y; lp = ly; }
      if (it < warmup) {
        // Robbins-Monro on the global scale towards 0.234 acceptance; step size decays so the scale settles.
        log_lambda += 2.0 * std::pow(++since_update + 10.0, -0.6) * (std::exp(log_alpha) - 0.234);
        acc.add(x);
        if (it >= warmup / 4) { lp_sum += lp; ++lp_count; }
        if (next_end < ends.size() && it + 1 == ends[next_end]) {
          ++next_end;
          if (acc.n > 2L * d + 2) {
            Eigen::MatrixXd c = optimal * acc.cov();
            c.diagonal() += 1e-12 * scale0.cwiseAbs2();  // keeps the factorisation positive definite
            Eigen::LLT<Eigen::MatrixXd> llt(c);
            if (llt.info() == Eigen::Success) { chol = llt.matrixL(); log_lambda = 0.0; since_update = 0; }
          }
          acc = Welford(d);
        }
      } else {
        ++out.proposed;
        out.accepted += accept ? 1 : 0;
        if ((it - warmup) % o.thin == 0 && kept < out.draws.rows()) {
          out.draws.row(kept) = x.transpose();
          out.lp(kept) = lp;
          ++kept;
        }
      }
    }
  }
  double mean_lp() const { return lp_count ? lp_sum / static_cast<double>(lp_count) : lp; }
};

}  // namespace

Eigen::MatrixXd McmcResult::pooled() const {
  long n = 0;
  for (const auto& c : chains) n += c.rows();
  Eigen::MatrixXd p(n, chains.empty() ? 0 : chains.front().cols());
  long r = 0;
  for (const auto& c : chains) { p.middleRows(r, c.rows()) = c; r += c.rows(); }
  return p;
}

Eigen::VectorXd McmcResult::pooled_log_density() const {
  long n = 0;
  for (const auto& c : log_density) n += c.size();
  Eigen::VectorXd p(n);
  long r = 0;
  for (const auto& c : log_density) { p.segment(r, c.size()) = c; r += c.size(); }
  return p;
}

McmcResult adaptive_metropolis(const LogDensity& f, const std::vector<Eigen::VectorXd>& starts,
                               const Eigen::VectorXd& initial_scale, const McmcOptions& o) {
  if (starts.empty()) throw std::invalid_argument("MCMC: no start points");
  const int warmup = o.warmup < 0 ? o.iterations / 2 : o.warmup;
  if (o.iterations - warmup < 4 * o.thin || o.thin < 1)
    throw std::invalid_argument(fmt::format("MCMC: {} iterations with {} warm-up leave too few draws", o.iterations, warmup));
  McmcResult r;
  std::vector<std::unique_ptr<Chain>> chains;
  for (std::size_t c = 0; c < starts.size(); ++c)
    chains.push_back(std::make_unique<Chain>(f, o, warmup, starts[c], initial_scale,
                                             splitmix(o.seed * 0x100000001b3ULL + c)));
  // Outlier chains (the rule of DREAM, Vrugt et al. 2009, with a fixed margin): at mid-warm-up a chain whose
  // mean log density over the second quarter of the warm-up lies more than 10 + d below the best chain's is
  // stuck in a region of negligible mass (e.g. a local mode at a box edge where the surrogate's prediction
  // variance grows); it restarts from the best chain's state and keeps its own random stream.
  const int half = warmup / 2;
  for (auto& c : chains) c->advance(0, half);
  std::size_t best = 0;
  for (std::size_t c = 1; c < chains.size(); ++c)
    if (chains[c]->mean_lp() > chains[best]->mean_lp()) best = c;
  const double margin = 10.0 + static_cast<double>(initial_scale.size());
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (c == best || chains[c]->mean_lp() >= chains[best]->mean_lp() - margin) continue;
    Chain& ch = *chains[c];
    ch.x = chains[best]->x;
    ch.lp = chains[best]->lp;
    ch.chol = chains[best]->chol;
    ch.log_lambda = chains[best]->log_lambda;
    ch.acc = Welford(ch.d);
    ++r.restarted;
  }
  long accepted = 0, proposed = 0;
  for (auto& c : chains) {
    c->advance(half, o.iterations);
    accepted += c->out.accepted;
    proposed += c->out.proposed;
    c->out.draws.conservativeResize(c->kept, c->d);
    c->out.lp.conservativeResize(c->kept);
    r.chains.push_back(std::move(c->out.draws));
    r.log_density.push_back(std::move(c->out.lp));
  }
  r.acceptance = proposed ? static_cast<double>(accepted) / static_cast<double>(proposed) : 0.0;
  const long d = starts.front().size();
  r.rhat.resize(d);
  r.ess.resize(d);
  for (long j = 0; j < d; ++j) {
    std::vector<Eigen::VectorXd> s;
    for (const auto& c : r.chains) s.push_back(c.col(j));
    r.rhat(j) = split_rhat(s);
    r.ess(j) = effective_sample_size(s);
  }
  return r;
}

}  // namespace granum::uncertainty
