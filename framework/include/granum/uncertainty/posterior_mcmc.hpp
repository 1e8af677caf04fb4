#pragma once
// Markov chain Monte Carlo for calibration posteriors: adaptive random-walk Metropolis (Haario, Saksman,
// Tamminen, Bernoulli 7 (2001) 223-242) with several independent chains, and the convergence diagnostics of
// Gelman et al., Bayesian Data Analysis 3rd ed. (split R-hat) and Geyer's initial monotone sequence estimator of
// the effective sample size (Geyer, Statist. Sci. 7 (1992) 473-483; the multi-chain form used by Stan).
//
// The proposal covariance is adapted (2.38^2/d times the chain's covariance, Haario et al.; the scale tuned
// towards the 0.234 acceptance rate of Roberts, Gelman & Gilks 1997) during the warm-up only and frozen
// afterwards, so the kept draws are an ordinary Metropolis chain. A chain stuck at mid-warm-up in a region of
// negligible density (mean log density 10 + d below the best chain's) restarts from the best chain's state
// (the outlier-chain rule of DREAM, Vrugt et al. 2009). Deterministic given the seed.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace granum::uncertainty {

struct McmcOptions {
  int chains = 4;
  int iterations = 20000;  // per chain, warm-up included
  int warmup = -1;         // -1: half of the iterations
  int thin = 1;            // keep every thin-th draw after warm-up
  std::uint64_t seed = 1;
};

struct McmcResult {
  std::vector<Eigen::MatrixXd> chains;  // per chain: kept draws × dims
  std::vector<Eigen::VectorXd> log_density;  // per chain: log density of each kept draw
  Eigen::VectorXd rhat;   // split R-hat per parameter
  Eigen::VectorXd ess;    // effective sample size per parameter (all chains together)
  double acceptance = 0;  // after warm-up, all chains
  int restarted = 0;      // chains restarted at mid-warm-up (outlier rule, see mcmc_sampler.cpp)
  Eigen::MatrixXd pooled() const;  // all kept draws stacked (chain 1 first)
  Eigen::VectorXd pooled_log_density() const;
};

using LogDensity = std::function<double(const Eigen::VectorXd&)>;

// starts: one start point per chain (finite log density). initial_scale: per-dimension sd of the first proposal.
McmcResult adaptive_metropolis(const LogDensity& log_density, const std::vector<Eigen::VectorXd>& starts,
                               const Eigen::VectorXd& initial_scale, const McmcOptions& options);

// Split R-hat of one scalar over several chains of equal length (each chain halved).
double split_rhat(const std::vector<Eigen::VectorXd>& chains);
// Effective sample size of one scalar over several chains (Geyer's initial monotone sequence).
double effective_sample_size(const std::vector<Eigen::VectorXd>& chains);

}  // namespace granum::uncertainty
