// An effect that varies between the replicates of one condition: every replicate is its own run, the runs are made
// in random order, and the response drifts with run order or follows a covariate measured per run. Such an effect
// inflates the pure error about as much as the lack of fit, so the lack-of-fit test sees nothing; drift and
// covariate candidates must be screened against the observation-level residuals whatever that test says. Rates
// over seeded sets (seeds are fixed, so every outcome is deterministic). GRANUM_TEST_REDUCED=1: 1/5 of the seeds,
// with looser bounds that the lack-of-fit gate still fails.
#include <catch2/catch.hpp>

#include "reduced_size.hpp"

#include <algorithm>

#include "granum/trace/trace.hpp"
#include "replicate_synthetic.hpp"

using namespace granum::trace;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_replicate_effects_cases {
namespace {
const std::vector<std::string> kFamily = {"A3",      "B3",  "A2B",  "AB2",    "A4",    "B4",         "A3B", "AB3",
                                          "A2B2",    "tan_deg", "log", "sqrt", "boxcox", "drift", "covariate:W"};

TraceResult trace(const TraceData& d) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(kFamily, d.factors));
}
bool reduced() { return granum::test::reduced_size(); }
std::uint64_t n_seeds(std::uint64_t n) { return reduced() ? n / 5 : n; }

// Sets in which `name` was added, and in which the lack-of-fit test was significant.
struct Count {
  int sets = 0, added = 0, flagged = 0;
};
Count count(std::uint64_t first, const replicate::Spec& s, const std::string& name) {
  Count c;
  for (std::uint64_t seed = first; seed < first + n_seeds(60); ++seed) {
    const auto r = trace(replicate::generate(seed, s));
    ++c.sets;
    c.added += r.added && *r.added == name;
    c.flagged += r.residual.testable && r.residual.p_value < r.alpha;
  }
  return c;
}
}  // namespace

TEST_CASE("a run-order drift in randomised runs is found although the lack of fit is within noise", "[trace][replicate_effects]") {
  // 13-run CCD x 4 runs per point, 52 runs in random order, sigma 0.5, the response drifting by 1.5 deg from the
  // first run to the last (drift sd over the runs 0.43, about sigma; the drift's nested F is ~ 40). The lack-of-fit
  // test flags few of these sets (the drift moves the condition means and their spread alike). Target: drift
  // added in >= 90 % of 60 sets (reduced: >= 10 of 12).
  replicate::Spec s;
  s.drift_total = 1.5;
  const Count c = count(9000, s, "drift");
  WARN("drift 1.5 deg over 52 randomised runs: added " << c.added << "/" << c.sets << ", lack of fit flagged "
       << c.flagged);
  if (reduced()) CHECK(c.added >= 10);
  else CHECK(c.added >= 54);
}

TEST_CASE("a covariate measured per run is found although the lack of fit is within noise", "[trace][replicate_effects]") {
  // W ~ N(0, 1) per run, independent of the factors, 0.5 deg per unit of W (sd of its effect = sigma; nested F ~ 50).
  // Target: covariate:W added in >= 90 % of 60 sets (reduced: >= 10 of 12).
  replicate::Spec s;
  s.covariate_effect = 0.5;
  const Count c = count(9100, s, "covariate:W");
  WARN("covariate 0.5 per unit, per run: added " << c.added << "/" << c.sets << ", lack of fit flagged " << c.flagged);
  if (reduced()) CHECK(c.added >= 10);
  else CHECK(c.added >= 54);
}

}  // namespace test_trace_replicate_effects_cases
