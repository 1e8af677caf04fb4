// Data with an undeclared effect at a known strength: the trace must flag the residual, rank the hidden effect
// first, recover its strength within the reported 95 % interval and bring the in-sample RMSE to the noise level.
// Plus the negative control (no hidden effect, 100 seeds) and the confounded control.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "granum/study/response_surface.hpp"
#include "granum/trace/trace.hpp"
#include "synthetic.hpp"

using namespace granum::trace;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_synthetic_cases {
namespace {
TraceResult trace(const TraceData& d, const std::vector<std::string>& cands) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(cands, d.factors));
}
const CandidateResult& find(const TraceResult& r, const std::string& name) {
  for (const auto& c : r.candidates)
    if (c.candidate.name == name) return c;
  throw std::runtime_error("no candidate " + name);
}
}  // namespace

// Each hidden effect over 40 seeds, at a strength where a good procedure has high power. In at least 38 of 40
// seeds (power >= 95 %) the trace must flag the residual, rank the hidden effect first and add it with a unique
// attribution; every time it adds it, the in-sample RMSE must be <= 1.5 noise sd and both the in-sample and the
// leave-one-condition-out RMSE must improve. The 95 % interval must cover the true strength in at least
// 34 of 40 seeds: for a correct 95 % interval P(Binomial(40, 0.95) <= 33) = 0.0034, so a correct interval fails
// this about once in 300 runs (seeds are fixed, so the outcome is deterministic). One seed missing is expected
// and is not a failure: demanding coverage on every seed would demand intervals wider than 95 %.
namespace {
struct Tally {
  int seeds = 0, flagged = 0, first = 0, added = 0, any_added = 0, covered = 0, rmse_ok = 0, loo_better = 0;
  int other = 0, other_named = 0;  // another candidate added; of those, reported not separable from the hidden one
};

void check_tally(const Tally& t, int min_added = 38) {
  WARN("seeds " << t.seeds << " flagged " << t.flagged << " ranked first " << t.first << " added " << t.added
                << " (any candidate " << t.any_added << ")"
                << " covered " << t.covered << " rmse ok " << t.rmse_ok << " loo better " << t.loo_better);
  CHECK(t.flagged >= 38);
  CHECK(t.first >= 38);
  CHECK(t.added >= min_added);
  CHECK(t.rmse_ok == t.added);
  CHECK(t.loo_better == t.added);
  // When the hidden effect is refused (e.g. a named value outside its interval) the next candidate in rank order
  // may be added; it must then be reported as not separable from the hidden one.
  CHECK(t.other_named == t.other);
  CHECK(t.covered >= 34);
}

void tally(Tally& t, const TraceResult& r, const std::string& name, double truth, double noise_sd) {
  ++t.seeds;
  t.flagged += r.significant && r.residual.p_value < 0.05;
  t.first += r.candidates.front().evaluated && r.candidates.front().candidate.name == name;
  const bool hidden = r.added && *r.added == name && r.attribution == "unique";
  t.added += hidden;
  t.any_added += r.added.has_value();
  if (r.added && *r.added != name) {
    ++t.other;
    t.other_named += r.attribution == "not_separable" &&
                     std::find(r.alternatives.begin(), r.alternatives.end(), name) != r.alternatives.end();
  }
  const auto& c = find(r, name);
  t.covered += c.evaluated && c.ci_low <= truth && truth <= c.ci_high;
  t.rmse_ok += hidden && r.error_after.rmse <= 1.5 * noise_sd;
  t.loo_better += hidden && r.error_after.loo_rmse < r.error_before.loo_rmse && r.error_after.rmse < r.error_before.rmse;
}
}  // namespace

TEST_CASE("hidden A3 term is found, ranked first, its strength recovered, RMSE brought to noise", "[trace][synthetic]") {
  const double sigma = 0.5, strength = 0.6;
  Tally t;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const auto d = synth::generate(
        seed, 3, [&](double a, double b, int) { return synth::quadratic(a, b) + strength * a * a * a; },
        [&](double m, std::mt19937_64& rng) { return m + sigma * synth::gauss(rng); });
    const auto r = trace(d, {"B3", "A2B", "A3", "tan_deg", "log"});
    tally(t, r, "A3", strength, sigma);
    if (find(r, "A3").evaluated) CHECK(find(r, "A3").ci_method == "t");
  }
  check_tally(t);
}

TEST_CASE("hidden tan transform is found and its strength recovered", "[trace][synthetic]") {
  // Truth: the quadratic holds for z = (180/pi) tan(y deg) (strength s = 1), noise on that scale, so the model
  // the trace fits is exactly the generating one. The noise sd on the original scale is sigma_z cos^2(y) (delta
  // method); the RMSE bound uses its root mean square over the observations.
  const double sigma_z = 0.6;
  const Transform tan1{TransformKind::TanDeg, 1.0};
  Tally t;
  for (std::uint64_t seed = 200; seed < 240; ++seed) {
    const auto d = synth::generate(
        seed, 3, [&](double a, double b, int) { return 60 + 25 * a + 5 * b + 2 * a * b - 1.0 * b * b; },
        [&](double z, std::mt19937_64& rng) { return tan1.inverse(z + sigma_z * synth::gauss(rng)); });
    double var = 0;
    for (int i = 0; i < d.n(); ++i) var += std::pow(sigma_z * std::pow(std::cos(d.y(i) * M_PI / 180), 2), 2);
    const auto r = trace(d, {"A3", "B3", "A2B", "tan_deg", "log"});
    tally(t, r, "tan_deg", 1.0, std::sqrt(var / d.n()));
    if (find(r, "tan_deg").evaluated) CHECK(find(r, "tan_deg").ci_method == "profile");
  }
  // A named transform is added only when its interval contains the named value, which a correct 95 % interval
  // misses in ~5 % of seeds (the coverage bound, 34 of 40), and not when its evidence rests on one outlying
  // condition inside the design (here the top corner, where tan bends the response most: 2 of 40 seeds), which is
  // also what a bad run there looks like. Bound 32 of 40; seen 33.
  check_tally(t, 32);
}

TEST_CASE("hidden run-order drift is found with a run-order column", "[trace][synthetic]") {
  // Runs in standard order (factorial, axial, centre), 3 observations per run: the situation randomisation
  // exists to protect against. With a randomised order the drift inflates the centre runs' pure error about as
  // much as the lack of fit, so the lack-of-fit test (the gate of the loop) has little power against it; the
  // negative result is documented in docs/trace.md.
  const double sigma = 0.3, drift = 0.3;
  Tally t;
  for (std::uint64_t seed = 300; seed < 340; ++seed) {
    const auto d = synth::generate(
        seed, 3, [&](double a, double b, int run) { return synth::quadratic(a, b) + drift * run; },
        [&](double m, std::mt19937_64& rng) { return m + sigma * synth::gauss(rng); }, false);
    const auto r = trace(d, {"A3", "B3", "A2B", "drift", "tan_deg"});
    tally(t, r, "drift", drift, sigma);
    // The drift also explains within-condition spread, so the lack of fit after is tested with it in the
    // saturated model.
    CHECK(r.error_after.lack_of_fit.testable);
  }
  check_tally(t);
}

TEST_CASE("negative control: data from the declared model alone rarely get a candidate added", "[trace][synthetic][null]") {
  // 100 seeds. Under the null the lack-of-fit F test is exact, so P(flagged) = alpha = 0.05, and a false positive
  // (flagged AND a candidate added) can only be rarer. Bound: at most 10 of 100. For a procedure whose true rate is
  // exactly 5 %, P(X >= 11 | Binomial(100, 0.05)) = 0.0115 (sum_{k>=11} C(100,k) 0.05^k 0.95^(100-k)), so the
  // bound is 5 % plus a binomial margin that a correct procedure exceeds about once in 90 runs of the test.
  int flagged = 0, false_positive = 0;
  for (std::uint64_t seed = 1000; seed < 1100; ++seed) {
    const auto d = synth::generate(
        seed, 3, [&](double a, double b, int) { return synth::quadratic(a, b); },
        [&](double m, std::mt19937_64& rng) { return m + 0.5 * synth::gauss(rng); });
    const auto r = trace(d, {"A3", "B3", "A2B", "tan_deg", "log"});
    flagged += r.significant;
    false_positive += r.significant && r.added.has_value();
  }
  INFO("flagged " << flagged << ", false positives " << false_positive << " of 100");
  CHECK(false_positive <= 10);
  CHECK(flagged <= 10);
  WARN("negative control: flagged " << flagged << "/100, candidate added " << false_positive << "/100");
}

TEST_CASE("confounded control: collinear candidates are reported as not separable", "[trace][synthetic][confounded]") {
  // On the CCD, A3 and AB2 have exactly proportional signatures once the quadratic is refitted (both reduce to
  // the pattern +-2 on the factorial and axial A points), and a covariate equal to A^3 in actual units is A3 up
  // to declared terms. The trace must say so, name a run that separates them, and not claim a unique attribution.
  const auto d = synth::generate(
      41, 3, [&](double a, double b, int) { return synth::quadratic(a, b) + 0.6 * a * a * a; },
      [&](double m, std::mt19937_64& rng) { return m + 0.5 * synth::gauss(rng); });
  const auto r = trace(d, {"A3", "AB2", "covariate:A_cubed", "B3"});
  REQUIRE(r.significant);
  auto pair = [&](const std::string& a, const std::string& b) -> const NotSeparable* {
    for (const auto& p : r.not_separable)
      if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return &p;
    return nullptr;
  };
  const NotSeparable* p = pair("A3", "AB2");
  REQUIRE(p);
  CHECK(std::abs(p->cos) > 0.95);
  REQUIRE(p->has_condition);
  CHECK_FALSE(p->condition_in_design);  // the separating run is a new one (a corner of the axial box)
  CHECK(std::abs(p->condition(0) - 0.30) == Approx(0.30));
  CHECK(std::abs(p->condition(1) - 0.30) == Approx(0.30));
  CHECK(pair("A3", "covariate:A_cubed"));
  CHECK_FALSE(pair("A3", "B3"));
  // Something is added (the improvement is real), but not attributed with false confidence.
  REQUIRE(r.added);
  CHECK(r.attribution == "not_separable");
  CHECK(!r.alternatives.empty());
}

TEST_CASE("the declared fit agrees with the study module (lack of fit, PRESS)", "[trace][consistency]") {
  const auto d = synth::generate(
      5, 2, [&](double a, double b, int) { return synth::quadratic(a, b) + 0.5 * a * a * a; },
      [&](double m, std::mt19937_64& rng) { return m + 0.5 * synth::gauss(rng); });
  const auto m = make_surrogate(d, "quadratic");
  const auto r = run_trace(d, m, parse_candidates({"A3"}, d.factors));
  const auto fit = granum::study::fit_response_surface(d.x, d.y, m.factors, m.coding, m.terms);
  const auto* lof = fit.anova_row("Lack of Fit");
  REQUIRE(lof);
  CHECK(r.residual.f == Approx(lof->f).epsilon(1e-9));
  CHECK(r.residual.p_value == Approx(lof->p).epsilon(1e-9));
  CHECK(r.error_before.press == Approx(fit.press).epsilon(1e-9));
  CHECK(r.error_before.pred_r2 == Approx(fit.pred_r2).epsilon(1e-9));
  CHECK(r.error_before.r2 == Approx(fit.r2).epsilon(1e-9));
}

}  // namespace test_trace_synthetic_cases
