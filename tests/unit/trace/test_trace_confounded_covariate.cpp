// A covariate that tracks a declared factor: its effect is absorbed by that factor's coefficient and leaves little
// or no lack of fit, so the lack-of-fit gate often stays quiet. Confounding must be reported whatever the gate says,
// for a candidate covariate and for a declared covariate column that is not a candidate. Rates over seeded sets as
// in test_trace_robust.cpp; bounds are binomial (seeds are fixed, so every outcome is deterministic).
// GRANUM_TEST_REDUCED=1: 1/25 of the seeds walk the same code and the rate bounds are not asserted.
#include <catch2/catch.hpp>

#include "reduced_size.hpp"

#include <algorithm>
#include <cmath>

#include "granum/trace/trace.hpp"
#include "granum/trace/trace_report.hpp"
#include "robust_synthetic.hpp"

using namespace granum::trace;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_confounded_covariate_cases {
namespace {
const std::vector<std::string> kTerms = {"A3", "B3", "A2B", "AB2", "A4", "B4", "A3B", "AB3", "A2B2",
                                         "tan_deg", "log", "sqrt", "boxcox"};

std::vector<std::string> with_covariate() {
  std::vector<std::string> c = kTerms;
  c.push_back("covariate:W");
  return c;
}
TraceResult trace(const TraceData& d, const std::vector<std::string>& cands) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(cands, d.factors));
}
std::uint64_t n_seeds(std::uint64_t n) { return granum::test::reduced_size() ? std::max<std::uint64_t>(2, n / 25) : n; }

// 13-run CCD x 4 observations, sigma 0.5, the declared quadratic plus 3 x W, W a per-run covariate.
robust::Spec covariate_data(std::function<double(double, double, std::mt19937_64&)> w) {
  robust::Spec s;
  s.replicates = 4;
  s.covariate = std::move(w);
  s.covariate_effect = 3.0;
  return s;
}

// W is reported confounded (entry with a VIF over the limit and a separating run, from `source`) in the result, in
// trace.json and as a warning.
bool reports_w(const TraceResult& r, const std::string& source = "candidate") {
  const auto it = std::find_if(r.confounded.begin(), r.confounded.end(),
                               [](const Confounding& c) { return c.candidate == "covariate:W"; });
  if (it == r.confounded.end() || it->source != source || !(it->vif >= TraceOptions{}.vif_limit) ||
      !it->has_condition)
    return false;
  const auto j = trace_to_json(r);
  const bool in_json = std::any_of(j["confounded"].begin(), j["confounded"].end(),
                                   [](const auto& e) { return e["candidate"] == "covariate:W"; });
  const bool warned = std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
    return w.rfind("confounding: covariate:W", 0) == 0;
  });
  return in_json && warned;
}
}  // namespace

#define RATE_CHECK(...) \
  if (!granum::test::reduced_size()) CHECK(__VA_ARGS__)

TEST_CASE("a covariate that tracks a factor is reported confounded whatever the lack-of-fit gate says", "[trace][robust][confounded_covariate]") {
  // W = a + 0.2 N(0, 1) per run (coded A; VIF vs the quadratic ~46) with a real effect 3 per unit of W: A's
  // coefficient absorbs most of it, and the gate fires in only ~60 % of sets (on W's scatter about A). W must be
  // reported confounded in >= 180 of 200 sets (90 %, the target; seen 200), as a candidate and as a declared
  // covariate that is not a candidate (seen 200), every time the gate is quiet too. Reported only when the gate
  // fired, it was reported in 124 of 200 as a candidate and never as a declared covariate.
  const auto spec = covariate_data([](double a, double, std::mt19937_64& rng) { return a + 0.2 * synth::gauss(rng); });
  const int seeds = 200;
  int as_candidate = 0, as_declared = 0, quiet_gate = 0, quiet_reported = 0;
  for (std::uint64_t seed = 8000; seed < 8000 + n_seeds(seeds); ++seed) {
    const auto d = robust::generate(seed, spec);
    const auto r = trace(d, with_covariate());
    as_candidate += reports_w(r);
    quiet_gate += !r.significant;
    quiet_reported += !r.significant && reports_w(r);
    const auto u = trace(d, kTerms);
    as_declared += reports_w(u, "declared covariate");
  }
  WARN("covariate tracking A: reported as candidate " << as_candidate << "/" << seeds << ", as declared covariate "
       << as_declared << "; gate quiet in " << quiet_gate << ", of which reported " << quiet_reported);
  RATE_CHECK(as_candidate >= 180);
  RATE_CHECK(as_declared >= 180);
  RATE_CHECK(quiet_reported == quiet_gate);
}

TEST_CASE("a covariate independent of the factors is not reported confounded", "[trace][robust][confounded_covariate][null]") {
  // False alarms. W = N(0, 1) per run, independent of the factors (VIF ~1.7), and W ~ b^3/8 + noise (VIF ~5.5:
  // related to B but not confounded), both with the real effect 3. Reported confounded in <= 10 of 200 sets each
  // (5 %; seen 1, a set whose W happens to have VIF 23, and 0).
  const int seeds = 200;
  int independent = 0, related = 0;
  const auto free_w = covariate_data([](double, double, std::mt19937_64& rng) { return synth::gauss(rng); });
  const auto cubic_w =
      covariate_data([](double, double b, std::mt19937_64& rng) { return b * b * b / 8 + 0.05 * synth::gauss(rng); });
  for (std::uint64_t seed = 8500; seed < 8500 + n_seeds(seeds); ++seed) {
    independent += reports_w(trace(robust::generate(seed, free_w), with_covariate()));
    related += reports_w(trace(robust::generate(seed + 300, cubic_w), with_covariate()));
  }
  WARN("covariate not confounded: reported for an independent W " << independent << "/" << seeds << ", for W ~ b^3 "
       << related << "/" << seeds);
  RATE_CHECK(independent <= 10);
  RATE_CHECK(related <= 10);
}

}  // namespace test_trace_confounded_covariate_cases
