// The paper's 90° calibration (Eq. 15 surface from Table 7, target data = Table 1 at 90°): one angle of repose
// identifies static friction A but not rolling friction B; a second response that sees B separates them.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "granum/io/csv_table.hpp"
#include "granum/uncertainty/identifiability.hpp"
#include "granum/uncertainty/posterior.hpp"
#include "granum/study/random.hpp"
#include "granum/study/response_surface.hpp"
#include "paper_data_dir.hpp"

using namespace granum::study;
using namespace granum::uncertainty;

namespace {
using granum::test::kPaper;

std::shared_ptr<const Surrogate> eq15_surrogate() {
  const auto t = granum::io::CsvTable::read(kPaper + "table7_ccd_particle_particle.csv");
  Eigen::MatrixXd x(static_cast<long>(t.rows()), 2);
  Eigen::VectorXd y(static_cast<long>(t.rows()));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    x(static_cast<long>(r), 0) = t.number(r, "A");
    x(static_cast<long>(r), 1) = t.number(r, "B");
    y(static_cast<long>(r)) = (t.number(r, "rep1_deg") + t.number(r, "rep2_deg") + t.number(r, "rep3_deg") + t.number(r, "rep4_deg")) / 4;
  }
  const std::vector<FactorCoding> coding{{"A", 0.15, 0.45}, {"B", 0.15, 0.45}};
  const auto fit = fit_response_surface(x, y, {"A", "B"}, coding, parse_model("quadratic", {"A", "B"}));
  return std::make_shared<Surrogate>(surrogate_from_fit(fit));
}

Observation table1(const std::string& tilt) {
  const auto t = granum::io::CsvTable::read(kPaper + "table1_measured_aor.csv");
  std::vector<double> y;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.string(r, "tilt_angle_deg") == tilt) y.push_back(t.number(r, "aor_deg"));
  return observation_from_values(y);
}

// A synthetic response surface fitted to a 13-run CCD of a known linear truth with N(0, tau^2) design noise.
std::shared_ptr<const Surrogate> synthetic_surrogate(const std::string& name, double c0, double ca, double cb,
                                                     double tau, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double lv[13][2] = {{0.15, 0.15}, {0.45, 0.15}, {0.15, 0.45}, {0.45, 0.45}, {0, 0.3}, {0.6, 0.3}, {0.3, 0},
                            {0.3, 0.6},   {0.3, 0.3},   {0.3, 0.3},   {0.3, 0.3},   {0.3, 0.3}, {0.3, 0.3}};
  Eigen::MatrixXd x(13, 2);
  Eigen::VectorXd y(13);
  for (int i = 0; i < 13; ++i) {
    x(i, 0) = lv[i][0];
    x(i, 1) = lv[i][1];
    double u1 = 0;
    do { u1 = uniform01(rng); } while (u1 <= 0);
    y(i) = c0 + ca * lv[i][0] + cb * lv[i][1] + tau * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * uniform01(rng));
  }
  auto fit = fit_response_surface(x, y, {"A", "B"}, {{"A", 0.15, 0.45}, {"B", 0.15, 0.45}}, parse_model("quadratic", {"A", "B"}));
  fit.model.response = name;
  auto s = surrogate_from_fit(fit);
  s.name = name;
  return std::make_shared<Surrogate>(s);
}

CalibrationProblem box_ab() {
  CalibrationProblem p;
  p.parameters = {Parameter{"A", 0.0, 0.6}, Parameter{"B", 0.0, 0.6}};
  return p;
}

PosteriorOptions options() {
  PosteriorOptions o;
  o.mcmc.iterations = 200000;
  o.mcmc.seed = 2024;
  return o;
}
}  // namespace

TEST_CASE("paper 90°: A identified, B not, and MCMC agrees with grid quadrature", "[posterior][identifiability][paper]") {
  const auto s90 = eq15_surrogate();
  CHECK(s90->predict(Eigen::Vector2d(0.3, 0.3)) == Approx(47.5541).margin(5e-4));  // Eq. 15 intercept
  const Observation obs = table1("90");
  CHECK(obs.n == 20);
  CHECK(obs.mean == Approx(36.178).margin(5e-4));
  CalibrationProblem pb = box_ab();
  pb.terms.push_back(pb.make_term("AOR 90°", s90, obs));
  const PosteriorResult post = sample_posterior(pb, options());
  INFO("A sd ratio " << post.parameters[0].sd_ratio << ", B sd ratio " << post.parameters[1].sd_ratio);
  CHECK(post.mcmc.rhat.maxCoeff() < 1.01);

  // Independent reference: the same posterior by quadrature on a 601 x 601 grid.
  const int g = 601;
  Eigen::MatrixXd w(g, g);
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) w(i, j) = pb.log_posterior(Eigen::Vector2d(0.6 * (i + 0.5) / g, 0.6 * (j + 0.5) / g));
  w = (w.array() - w.maxCoeff()).exp().matrix();
  w /= w.sum();
  const Eigen::VectorXd ma = w.rowwise().sum(), mb = w.colwise().sum();
  auto moments = [&](const Eigen::VectorXd& m, double& mean, double& sd) {
    mean = 0;
    double m2 = 0;
    for (int i = 0; i < g; ++i) {
      const double v = 0.6 * (i + 0.5) / g;
      mean += m(i) * v;
      m2 += m(i) * v * v;
    }
    sd = std::sqrt(m2 - mean * mean);
  };
  double mean_a, sd_a, mean_b, sd_b;
  moments(ma, mean_a, sd_a);
  moments(mb, mean_b, sd_b);
  CHECK(post.parameters[0].mean == Approx(mean_a).margin(3 * sd_a / std::sqrt(post.parameters[0].ess)));
  CHECK(post.parameters[1].mean == Approx(mean_b).margin(3 * sd_b / std::sqrt(post.parameters[1].ess)));
  CHECK(post.parameters[0].sd == Approx(sd_a).epsilon(0.05));
  CHECK(post.parameters[1].sd == Approx(sd_b).epsilon(0.05));

  // Exact HDR of a 2-parameter problem holds 95 % of the quadrature mass.
  REQUIRE(post.hdr);
  double inside = 0;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j)
      if (post.hdr->at(0.6 * (i + 0.5) / g, 0.6 * (j + 0.5) / g) >= post.hdr->threshold) inside += w(i, j);
  CHECK(inside == Approx(0.95).margin(0.02));

  const IdentifiabilityReport rep = identifiability_report(pb, post, {});
  CHECK(rep.parameters[0].identified);
  CHECK(rep.parameters[0].profile.verdict == "identified");
  CHECK(rep.parameters[1].profile.verdict == "flat: not identified");
  CHECK_FALSE(rep.parameters[1].identified);
  CHECK(rep.parameters[1].sd_ratio > 0.85);   // B's posterior is (almost) its prior
  CHECK(rep.parameters[0].sd_ratio < 0.4);
  // Profile of A against brute force (max over a 1201-node B line for each A of a 241-node grid): the interval
  // holds the README's iso-line span 0.150-0.332 widened by the noise band (wide at the B = 0 edge, where the
  // surface is extrapolated and its prediction variance is large).
  {
    std::vector<double> prof;
    double lmax = -INFINITY;
    for (int i = 0; i <= 240; ++i) {
      double best = -INFINITY;
      for (int j = 0; j <= 1200; ++j) best = std::max(best, pb.log_likelihood(Eigen::Vector2d(0.6 * i / 240, 0.6 * j / 1200)));
      prof.push_back(best);
      lmax = std::max(lmax, best);
    }
    double lo = 1, hi = 0;
    for (int i = 0; i <= 240; ++i)
      if (2 * (lmax - prof[static_cast<std::size_t>(i)]) <= 3.841459) { lo = std::min(lo, 0.6 * i / 240); hi = std::max(hi, 0.6 * i / 240); }
    INFO("brute-force profile interval of A [" << lo << ", " << hi << "]");
    CHECK(rep.parameters[0].profile.low == Approx(lo).margin(0.004));
    CHECK(rep.parameters[0].profile.high == Approx(hi).margin(0.004));
    CHECK(rep.parameters[0].profile.low < 0.150);
    CHECK(rep.parameters[0].profile.high > 0.332);
    CHECK(rep.parameters[0].profile.high < 0.45);
  }
  // At the paper's point the AOR gradient is ~95 °/unit in A vs ~4 °/unit in B: B's sensitivity ratio
  // at the MAP is small wherever on the ridge the MAP lies (the gradient ratio varies along the line).
  CHECK(rep.parameters[0].sensitivity_ratio == 1.0);
  CHECK(rep.parameters[1].sensitivity_ratio < 0.3);

  // Solution set: the iso-line of the measured mean and its thickness.
  const SolutionBand band = solution_band(pb, pb.terms[0], post.map, 0, 1);
  REQUIRE_FALSE(band.empty());
  CHECK(band.range_min(0) == Approx(0.150).margin(0.005));
  CHECK(band.range_max(0) == Approx(0.332).margin(0.005));
  CHECK(band.range_min(1) == Approx(0.0).margin(1e-6));
  CHECK(band.range_max(1) == Approx(0.6).margin(1e-6));
  CHECK(band.thickness_median > 0.005);
  CHECK(band.thickness_median < 0.05);
}

TEST_CASE("paper 90° plus a response that sees B: B identified, and the separating experiment is named",
          "[posterior][identifiability][paper]") {
  const auto s90 = eq15_surrogate();
  // Candidates: a heap test with a clear B slope, and a drum-speed variant that sees almost only A.
  const auto heap = synthetic_surrogate("heap AOR", 25.0, 15.0, 40.0, 0.3, 5);
  const auto speed = synthetic_surrogate("drum AOR at 10 rpm", 20.0, 60.0, 2.0, 0.3, 6);
  CalibrationProblem pb = box_ab();
  pb.terms.push_back(pb.make_term("AOR 90°", s90, table1("90")));
  const PosteriorResult post = sample_posterior(pb, options());
  std::vector<CandidateExperiment> cands;
  for (const auto& s : {speed, heap}) {
    CandidateExperiment c;
    c.name = s->name;
    c.surrogate = s;
    c.parameter = {0, 1};
    c.fixed = {0, 0};
    c.noise_sd = 0.5;
    c.replicates = 5;
    cands.push_back(c);
  }
  const IdentifiabilityReport rep = identifiability_report(pb, post, cands);
  REQUIRE(rep.candidates.size() == 2);
  REQUIRE(rep.best_candidate == 1);
  CHECK(rep.candidates[1].name == "heap AOR");
  CHECK(rep.candidates[1].sd_ratio[1] <= 0.1);   // expected B sd ratio after the heap test
  CHECK(rep.candidates[0].sd_ratio[1] > 0.5);    // the A-only response leaves B unidentified
  CHECK(rep.candidates[1].volume_shrink < rep.candidates[0].volume_shrink);

  // Now measure the heap test (5 replicates, sd 0.5, at a truth on the 90° iso-line) and recompute the posterior.
  // Truth: B = 0.3 and A on the 90° iso-line of the measured mean (bisection; the surface rises with A).
  const double target = table1("90").mean;
  double lo = 0.0, hi = 0.6;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (s90->predict(Eigen::Vector2d(mid, 0.3)) < target ? lo : hi) = mid;
  }
  const Eigen::Vector2d truth(0.5 * (lo + hi), 0.3);
  std::mt19937_64 rng(99);
  std::vector<double> y;
  for (int i = 0; i < 5; ++i) {
    double u1 = 0;
    do { u1 = uniform01(rng); } while (u1 <= 0);
    y.push_back(25.0 + 15.0 * truth(0) + 40.0 * truth(1) + 0.5 * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * uniform01(rng)));
  }
  CalibrationProblem both = pb;
  both.terms.push_back(both.make_term("heap AOR", heap, observation_from_values(y)));
  const PosteriorResult post2 = sample_posterior(both, options());
  INFO("B sd ratio with the heap test " << post2.parameters[1].sd_ratio);
  CHECK(post2.parameters[1].sd_ratio <= 0.1);
  CHECK(post2.parameters[1].low < truth(1));
  CHECK(post2.parameters[1].high > truth(1));
  const IdentifiabilityReport rep2 = identifiability_report(both, post2, {});
  CHECK(rep2.parameters[0].identified);
  CHECK(rep2.parameters[1].identified);
}
