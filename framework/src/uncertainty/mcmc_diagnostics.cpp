// Convergence diagnostics of MCMC output: split R-hat (Gelman et al., BDA3 §11.4) and the effective sample size
// with Geyer's initial monotone sequence over several chains (BDA3 §11.5; the form used by Stan).
#include <algorithm>
#include <cmath>
#include <limits>

#include "granum/uncertainty/posterior_mcmc.hpp"

namespace granum::uncertainty {

namespace {
double mean(const Eigen::VectorXd& v) { return v.mean(); }
double var_unbiased(const Eigen::VectorXd& v) {
  const double m = v.mean();
  return (v.array() - m).square().sum() / static_cast<double>(v.size() - 1);
}
}  // namespace

double split_rhat(const std::vector<Eigen::VectorXd>& chains) {
  std::vector<Eigen::VectorXd> halves;
  long n = std::numeric_limits<long>::max();
  for (const auto& c : chains) n = std::min<long>(n, c.size() / 2);
  if (chains.empty() || n < 2) return std::numeric_limits<double>::quiet_NaN();
  for (const auto& c : chains) {
    halves.push_back(c.head(n));
    halves.push_back(c.segment(c.size() - n, n));
  }
  const double m = static_cast<double>(halves.size());
  double w = 0, grand = 0;
  Eigen::VectorXd means(static_cast<long>(halves.size()));
  for (std::size_t i = 0; i < halves.size(); ++i) {
    means(static_cast<long>(i)) = mean(halves[i]);
    w += var_unbiased(halves[i]) / m;
    grand += means(static_cast<long>(i)) / m;
  }
  const double b = static_cast<double>(n) * (means.array() - grand).square().sum() / (m - 1);
  if (!(w > 0)) return b > 0 ? std::numeric_limits<double>::infinity() : 1.0;  // constant chains
  const double var_plus = (static_cast<double>(n) - 1) / static_cast<double>(n) * w + b / static_cast<double>(n);
  return std::sqrt(var_plus / w);
}

double effective_sample_size(const std::vector<Eigen::VectorXd>& chains) {
  long n = std::numeric_limits<long>::max();
  for (const auto& c : chains) n = std::min<long>(n, c.size());
  if (chains.empty() || n < 4) return std::numeric_limits<double>::quiet_NaN();
  const double m = static_cast<double>(chains.size());
  std::vector<Eigen::VectorXd> centred;
  double w = 0, grand = 0;
  Eigen::VectorXd means(static_cast<long>(chains.size()));
  for (std::size_t i = 0; i < chains.size(); ++i) {
    const Eigen::VectorXd c = chains[i].head(n);
    means(static_cast<long>(i)) = c.mean();
    centred.push_back(c.array() - c.mean());
    w += var_unbiased(c) / m;
    grand += means(static_cast<long>(i)) / m;
  }
  const double b_over_n = m > 1 ? (means.array() - grand).square().sum() / (m - 1) : 0.0;
  const double var_plus = (static_cast<double>(n) - 1) / static_cast<double>(n) * w + b_over_n;
  if (!(var_plus > 0)) return m * static_cast<double>(n);
  // rho_t = 1 - (W - mean autocovariance at lag t) / var_plus; autocovariances are the biased (1/n) ones.
  auto rho = [&](long t) {
    double acov = 0;
    for (const auto& c : centred) acov += c.head(n - t).dot(c.tail(n - t)) / static_cast<double>(n) / m;
    return 1.0 - (w - acov) / var_plus;
  };
  // Geyer: sum pairs P_k = rho_2k + rho_2k+1 while positive, made monotone non-increasing.
  double tau = -1.0;
  double prev_pair = std::numeric_limits<double>::infinity();
  for (long t = 0; t + 1 < n; t += 2) {
    double pair = (t == 0 ? 1.0 : rho(t)) + rho(t + 1);
    if (!(pair > 0)) break;
    pair = std::min(pair, prev_pair);
    tau += 2.0 * pair;
    prev_pair = pair;
  }
  tau = std::max(tau, 1.0 / std::log10(m * static_cast<double>(n)));  // Stan's guard for antithetic chains
  return m * static_cast<double>(n) / tau;
}

}  // namespace granum::uncertainty
