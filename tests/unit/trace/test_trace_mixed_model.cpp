// The mixed model the trace reports beside its run-means analysis when observations are sub-samples of runs:
// against independent computations in this file (OLS on the run means, nested-ANOVA moment estimators, a
// brute-force GLS with the explicit covariance matrix), in trace.json and in the Markdown report.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "granum/trace/trace.hpp"
#include "granum/trace/trace_report.hpp"
#include "robust_synthetic.hpp"

using namespace granum::trace;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_mixed_model_cases {
namespace {
TraceResult mm_trace(const TraceData& d) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates({"A3", "B3"}, d.factors));
}

// The declared quadratic in coded units (0.30 ± 0.15 per unit), columns in the order the trace names them.
Eigen::MatrixXd mm_coded_quadratic(const TraceData& d, const std::vector<std::string>& terms) {
  REQUIRE(terms == std::vector<std::string>{"Intercept", "A", "B", "AB", "A2", "B2"});
  Eigen::MatrixXd x(d.n(), 6);
  for (int i = 0; i < d.n(); ++i) {
    const double a = (d.x(i, 0) - 0.30) / 0.15, b = (d.x(i, 1) - 0.30) / 0.15;
    x.row(i) << 1, a, b, a * b, a * a, b * b;
  }
  return x;
}

// Per observation its run (0-based), from the declared run ids.
std::vector<int> mm_runs(const TraceData& d) {
  std::vector<int> run;
  for (long id : d.run_id) run.push_back(static_cast<int>(id - 1001));
  return run;
}
}  // namespace

TEST_CASE("trace mixed model: balanced runs equal the run-means analysis and the ANOVA moments", "[trace][mixed]") {
  robust::Spec s;
  s.run_sd = 0.5;
  s.sd = [](double, double) { return 0.2; };
  s.run_ids = true;
  int positive = 0;
  for (std::uint64_t seed = 3100; seed < 3120; ++seed) {
    const TraceData d = robust::generate(seed, s);
    const TraceResult r = mm_trace(d);
    REQUIRE(r.pseudo_replication.detected);
    const auto& mm = r.pseudo_replication.mixed_model;
    REQUIRE(mm.fitted);
    CHECK(mm.runs == 13);
    CHECK(mm.observations == 39);
    // GLS on balanced runs is OLS on the run means: the trace's declared coefficients, to rounding.
    for (std::size_t j = 0; j < r.declared_coefficients.size(); ++j)
      CHECK(std::abs(mm.beta(static_cast<long>(j)) - r.declared_coefficients[j]) <=
            1e-8 * std::max(1.0, std::abs(r.declared_coefficients[j])));
    // Moment estimators computed here: MS_within, and MS_between_runs from the residual of the run means.
    const Eigen::MatrixXd x = mm_coded_quadratic(d, r.declared_terms);
    const std::vector<int> run = mm_runs(d);
    Eigen::VectorXd means = Eigen::VectorXd::Zero(13);
    Eigen::MatrixXd xr(13, 6);
    for (int i = 0; i < d.n(); ++i) {
      means(run[static_cast<std::size_t>(i)]) += d.y(i) / 3.0;
      xr.row(run[static_cast<std::size_t>(i)]) = x.row(i);
    }
    double ss_within = 0;
    for (int i = 0; i < d.n(); ++i) ss_within += std::pow(d.y(i) - means(run[static_cast<std::size_t>(i)]), 2);
    const Eigen::VectorXd bm = (xr.transpose() * xr).ldlt().solve(xr.transpose() * means);
    const double ms_within = ss_within / (39 - 13), ms_between = 3 * (means - xr * bm).squaredNorm() / (13 - 6);
    const double s2_run = (ms_between - ms_within) / 3;
    if (s2_run <= 0) continue;
    ++positive;
    CHECK(mm.s2_e == Approx(ms_within).epsilon(1e-8));
    CHECK(mm.s2_run == Approx(s2_run).epsilon(1e-8));
    CHECK(mm.icc == Approx(s2_run / (s2_run + ms_within)).epsilon(1e-8));
  }
  CHECK(positive >= 18);  // run sd 0.5 against sub-sample sd 0.2/sqrt(3): the moment estimator is positive
}

TEST_CASE("trace mixed model: unbalanced runs against a brute-force GLS, in trace.json and Markdown",
          "[trace][mixed]") {
  robust::Spec s;
  s.run_sd = 0.5;
  s.sd = [](double, double) { return 0.2; };
  s.run_ids = true;
  const TraceData full = robust::generate(3300, s);
  // Drop the last observation of every third run: runs of 2 and 3 observations.
  std::vector<int> keep;
  for (int i = 0; i < full.n(); ++i)
    if (!(i % 3 == 2 && (i / 3) % 3 == 0)) keep.push_back(i);
  const long n = static_cast<long>(keep.size());
  Eigen::MatrixXd xa(n, 2);
  Eigen::VectorXd y(n), order(n);
  for (long k = 0; k < n; ++k) {
    const int i = keep[static_cast<std::size_t>(k)];
    xa.row(k) = full.x.row(i);
    y(k) = full.y(i);
    order(k) = (*full.run_order)(i);
  }
  TraceData d = make_trace_data(xa, y, {"A", "B"}, "aor_deg");
  d.run_order = order;
  for (long k = 0; k < n; ++k) d.run_id.push_back(full.run_id[static_cast<std::size_t>(keep[static_cast<std::size_t>(k)])]);
  const TraceResult r = mm_trace(d);
  REQUIRE(r.pseudo_replication.detected);
  const auto& mm = r.pseudo_replication.mixed_model;
  REQUIRE(mm.fitted);
  CHECK(mm.observations == n);
  // Brute force: V = s2_e I + s2_run Z Z', beta = (X'V^-1 X)^-1 X'V^-1 y with the reported variances.
  const Eigen::MatrixXd x = mm_coded_quadratic(d, r.declared_terms);
  const std::vector<int> run = mm_runs(d);
  Eigen::MatrixXd v = mm.s2_e * Eigen::MatrixXd::Identity(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      if (run[static_cast<std::size_t>(i)] == run[static_cast<std::size_t>(j)]) v(i, j) += mm.s2_run;
  const Eigen::LDLT<Eigen::MatrixXd> vl(v);
  const Eigen::MatrixXd a = x.transpose() * vl.solve(x);
  const Eigen::VectorXd beta = a.ldlt().solve(x.transpose() * vl.solve(y));
  const Eigen::MatrixXd cov = a.inverse();
  for (long j = 0; j < 6; ++j) {
    CHECK(mm.beta(j) == Approx(beta(j)).epsilon(1e-8).margin(1e-10));
    CHECK(mm.se(j) == Approx(std::sqrt(cov(j, j))).epsilon(1e-8));
  }
  // Unbalanced: GLS weighs the runs of 3 more than the run means do, so it differs from OLS on the means.
  double differs = 0;
  for (long j = 0; j < 6; ++j) differs = std::max(differs, std::abs(mm.beta(j) - r.declared_coefficients[static_cast<std::size_t>(j)]));
  CHECK(differs > 1e-6);

  const auto j = trace_to_json(r)["pseudo_replication"]["mixed_model"];
  for (const char* k : {"s2_run", "s2_e", "icc", "lr", "lr_p", "beta", "se", "terms", "boundary", "df"})
    CHECK(j.contains(k));
  CHECK(j["beta"].size() == 6);
  CHECK(j["s2_run"].get<double>() == Approx(mm.s2_run));
  CHECK(j["lr_p"].get<double>() < 0.01);  // run sd 0.5 against sub-sample sd 0.2: the run effect is clear
  const std::string md = trace_to_markdown(r);
  CHECK(md.find(fmt::format("Mixed model on all {} observations", n)) != std::string::npos);
  CHECK(md.find("| term | run means (OLS) | mixed model (GLS) | SE |") != std::string::npos);

  // Independent observations (no run ids, one value a row): no mixed model in the report.
  const TraceResult plain = mm_trace(robust::generate(3301, robust::Spec{}));
  CHECK_FALSE(plain.pseudo_replication.detected);
  CHECK(trace_to_json(plain)["pseudo_replication"]["mixed_model"].is_null());
  CHECK(trace_to_markdown(plain).find("Mixed model") == std::string::npos);
}

}  // namespace test_trace_mixed_model_cases
