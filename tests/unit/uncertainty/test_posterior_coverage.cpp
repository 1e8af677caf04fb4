// Frequentist coverage of the posterior's 95 % intervals, computed over synthetic calibrations whose true
// parameters are drawn from the prior. Each dataset repeats the whole chain of a real calibration: two response
// surfaces fitted to noisy 13-run CCDs of known quadratic truths (so the surrogates carry their own prediction
// error), five measured replicates of each response at the true point, then the MCMC posterior. Two noise
// levels a factor 20 apart (design and measurement noise scaled together).
// Run alone with:  test_uncertainty "[coverage]"
#include <catch2/catch.hpp>

#include "reduced_size.hpp"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "granum/uncertainty/posterior.hpp"
#include "granum/study/random.hpp"
#include "granum/study/response_surface.hpp"

using namespace granum::study;
using namespace granum::uncertainty;

namespace {
double normal(std::mt19937_64& rng) {
  double u1 = 0;
  do { u1 = uniform01(rng); } while (u1 <= 0);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * uniform01(rng));
}
// The true responses (both see both parameters, with different slopes: the pair is identified).
double truth1(double p, double q) { return 10 + 8 * p + 3 * q + 1.5 * p * q - 2 * p * p; }
double truth2(double p, double q) { return 5 + 2 * p + 9 * q + 1.0 * p * q - 1.0 * q * q; }

std::shared_ptr<const Surrogate> fitted(double (*f)(double, double), double tau, std::mt19937_64& rng) {
  // CCD in coded units: factorial at +-1 (0.25, 0.75), axial +-2 (0, 1), 5 centre runs.
  const double c[13][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}, {-2, 0}, {2, 0}, {0, -2}, {0, 2}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}};
  Eigen::MatrixXd x(13, 2);
  Eigen::VectorXd y(13);
  for (int i = 0; i < 13; ++i) {
    x(i, 0) = 0.5 + 0.25 * c[i][0];
    x(i, 1) = 0.5 + 0.25 * c[i][1];
    y(i) = f(x(i, 0), x(i, 1)) + tau * normal(rng);
  }
  const auto fit = fit_response_surface(x, y, {"p", "q"}, {{"p", 0.25, 0.75}, {"q", 0.25, 0.75}},
                                        parse_model("quadratic", {"p", "q"}));
  return std::make_shared<Surrogate>(surrogate_from_fit(fit));
}

struct Coverage {
  int datasets = 0;
  int covered[2] = {0, 0};
  double mean_sd_ratio[2] = {0, 0};
  double worst_rhat = 0;
  int unconverged = 0;  // datasets with split R-hat > 1.1 (counted in the coverage as they are)
};

Coverage run(double sigma, int datasets, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Coverage cov;
  for (int k = 0; k < datasets; ++k) {
    const double p = uniform01(rng), q = uniform01(rng);  // truth from the prior (uniform on the box)
    CalibrationProblem pb;
    pb.parameters = {Parameter{"p", 0, 1}, Parameter{"q", 0, 1}};
    const auto s1 = fitted(truth1, 0.5 * sigma, rng);
    const auto s2 = fitted(truth2, 0.5 * sigma, rng);
    std::vector<double> y1, y2;
    for (int r = 0; r < 5; ++r) {
      y1.push_back(truth1(p, q) + sigma * normal(rng));
      y2.push_back(truth2(p, q) + sigma * normal(rng));
    }
    pb.terms.push_back(pb.make_term("r1", s1, observation_from_values(y1)));
    pb.terms.push_back(pb.make_term("r2", s2, observation_from_values(y2)));
    PosteriorOptions o;
    o.mcmc.chains = 4;
    o.mcmc.iterations = 3000;
    o.mcmc.warmup = 1000;
    o.mcmc.seed = seed * 1000 + static_cast<std::uint64_t>(k);
    o.hdr = false;
    o.start_candidates = 10;
    const PosteriorResult post = sample_posterior(pb, o);
    const double t[2] = {p, q};
    for (int j = 0; j < 2; ++j) {
      cov.covered[j] += post.parameters[static_cast<std::size_t>(j)].low <= t[j] && t[j] <= post.parameters[static_cast<std::size_t>(j)].high;
      cov.mean_sd_ratio[j] += post.parameters[static_cast<std::size_t>(j)].sd_ratio / datasets;
    }
    cov.worst_rhat = std::max(cov.worst_rhat, post.mcmc.rhat.maxCoeff());
    cov.unconverged += post.mcmc.rhat.maxCoeff() > 1.1 ? 1 : 0;
    ++cov.datasets;
  }
  return cov;
}
}  // namespace

TEST_CASE("95 % posterior intervals cover the truth 95 % +- 3 % at two noise levels", "[coverage][posterior]") {
  // GRANUM_TEST_REDUCED=1 (the sanitizer pass, scripts/sanitize.sh): 60 datasets instead of 500 exercise the same
  // code for memory errors; the band is widened to what 60 datasets can tell (binomial sd 2.8 %: 0.80 is 5 sd below).
  const bool reduced = granum::test::reduced_size();
  const int datasets = reduced ? 60 : 500;
  const double lo = reduced ? 0.80 : 0.92, hi = reduced ? 1.0 : 0.98;
  for (const double sigma : {0.05, 1.0}) {
    const Coverage c = run(sigma, datasets, sigma < 0.5 ? 17 : 18);
    for (int j = 0; j < 2; ++j) {
      const double rate = static_cast<double>(c.covered[j]) / c.datasets;
      WARN("noise sd " << sigma << ", parameter " << (j ? "q" : "p") << ": coverage " << rate << " over " << c.datasets
                       << " datasets, mean posterior/prior sd ratio " << c.mean_sd_ratio[j] << ", R-hat > 1.1 in " << c.unconverged << " datasets");
      CHECK(rate >= lo);
      CHECK(rate <= hi);
      // Both parameters are identified at both levels (the coverage claim is about identified parameters).
      CHECK(c.mean_sd_ratio[j] < 0.5);
    }
  }
}
