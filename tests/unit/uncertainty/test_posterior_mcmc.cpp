// The sampler and its diagnostics against targets with known answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "granum/uncertainty/posterior_mcmc.hpp"
#include "granum/study/random.hpp"

using namespace granum::study;
using namespace granum::uncertainty;

namespace {
// Independent normal draws for reference chains (Box-Muller on the raw generator output).
double mcmc_normal(std::mt19937_64& rng) {
  double u1 = 0;
  do { u1 = uniform01(rng); } while (u1 <= 0);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * uniform01(rng));
}
}  // namespace

TEST_CASE("adaptive Metropolis reproduces a correlated Gaussian's mean and covariance", "[posterior][mcmc]") {
  Eigen::Vector2d mu(1.0, -2.0);
  Eigen::Matrix2d cov;
  cov << 1.0, 0.95 * 0.1 * 1.0, 0.95 * 0.1 * 1.0, 0.01;  // sd 1 and 0.1, correlation 0.95
  const Eigen::Matrix2d prec = cov.inverse();
  auto logp = [&](const Eigen::VectorXd& x) {
    const Eigen::Vector2d d = x - mu;
    return -0.5 * d.dot(prec * d);
  };
  McmcOptions o;
  o.chains = 4;
  o.iterations = 20000;
  o.seed = 7;
  const std::vector<Eigen::VectorXd> starts{Eigen::Vector2d(-3, 0), Eigen::Vector2d(4, -1), Eigen::Vector2d(0, -3),
                                            Eigen::Vector2d(2, -2.5)};
  const McmcResult r = adaptive_metropolis(logp, starts, Eigen::Vector2d(0.5, 0.5), o);
  const Eigen::MatrixXd s = r.pooled();
  REQUIRE(s.rows() == 4 * 10000);
  const Eigen::RowVector2d m = s.colwise().mean();
  const Eigen::MatrixXd c = (s.rowwise() - m).transpose() * (s.rowwise() - m) / static_cast<double>(s.rows() - 1);
  // Monte Carlo error of the mean is sd / sqrt(ESS); 5 of those is a generous, still failing, bound.
  CHECK(std::abs(m(0) - mu(0)) < 5 * 1.0 / std::sqrt(r.ess(0)));
  CHECK(std::abs(m(1) - mu(1)) < 5 * 0.1 / std::sqrt(r.ess(1)));
  CHECK(std::sqrt(c(0, 0)) == Approx(1.0).epsilon(0.06));
  CHECK(std::sqrt(c(1, 1)) == Approx(0.1).epsilon(0.06));
  CHECK(c(0, 1) / std::sqrt(c(0, 0) * c(1, 1)) == Approx(0.95).margin(0.01));
  CHECK(r.rhat.maxCoeff() < 1.01);
  CHECK(r.ess.minCoeff() > 1000);
  // Roberts-Gelman-Gilks: the tuned random walk accepts 0.2-0.45 of proposals in low dimension.
  CHECK(r.acceptance > 0.15);
  CHECK(r.acceptance < 0.5);

  // Deterministic given the seed; another seed gives other draws.
  const McmcResult r2 = adaptive_metropolis(logp, starts, Eigen::Vector2d(0.5, 0.5), o);
  CHECK(r2.pooled() == s);
  o.seed = 8;
  const McmcResult r3 = adaptive_metropolis(logp, starts, Eigen::Vector2d(0.5, 0.5), o);
  CHECK(r3.pooled() != s);
}

TEST_CASE("split R-hat flags chains that disagree and passes chains that agree", "[posterior][mcmc]") {
  std::mt19937_64 rng(3);
  std::vector<Eigen::VectorXd> same, shifted, drifting;
  for (int c = 0; c < 4; ++c) {
    Eigen::VectorXd a(2000), b(2000), t(2000);
    for (int i = 0; i < 2000; ++i) {
      a(i) = mcmc_normal(rng);
      b(i) = mcmc_normal(rng) + (c == 0 ? 1.0 : 0.0);  // one chain stuck elsewhere
      t(i) = mcmc_normal(rng) + 2.0 * i / 2000.0;       // every chain trends: only the split halves see it
    }
    same.push_back(a);
    shifted.push_back(b);
    drifting.push_back(t);
  }
  CHECK(split_rhat(same) < 1.01);
  CHECK(split_rhat(shifted) > 1.05);
  CHECK(split_rhat(drifting) > 1.1);  // expected sqrt(1.369 / 1.083) = 1.124 for this drift
}

TEST_CASE("effective sample size of independent and AR(1) chains", "[posterior][mcmc]") {
  std::mt19937_64 rng(11);
  const int n = 20000;
  std::vector<Eigen::VectorXd> iid, ar;
  const double phi = 0.9;
  for (int c = 0; c < 4; ++c) {
    Eigen::VectorXd a(n), b(n);
    double x = mcmc_normal(rng) / std::sqrt(1 - phi * phi);
    for (int i = 0; i < n; ++i) {
      a(i) = mcmc_normal(rng);
      x = phi * x + mcmc_normal(rng);
      b(i) = x;
    }
    iid.push_back(a);
    ar.push_back(b);
  }
  CHECK(effective_sample_size(iid) == Approx(4.0 * n).epsilon(0.1));
  // AR(1): integrated autocorrelation time (1 + phi) / (1 - phi) = 19.
  CHECK(effective_sample_size(ar) == Approx(4.0 * n / 19.0).epsilon(0.15));
}
