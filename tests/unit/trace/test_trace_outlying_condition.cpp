// A whole bad run: every replicate of one factorial run of the 13-run CCD shifted together (a wrong setting, a bad
// batch). Its spread is ordinary and the fit follows its mean part of the way, so no single observation stands out;
// the condition mean does. The trace must name that condition as outlying, advise re-running it (not adding runs
// near it), and not add an effect fitted to it. Rates over seeded sets as in test_trace_robust.cpp; bounds are
// binomial (seeds are fixed, so every outcome is deterministic). GRANUM_TEST_REDUCED=1: 1/25 of the seeds walk the
// same code and the rate bounds are not asserted.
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
namespace test_trace_outlying_condition_cases {
namespace {
// Polynomial terms that can bend towards one corner, the named transforms and free Box-Cox.
const std::vector<std::string> kFamily = {"A3", "B3", "A2B", "AB2", "A4", "B4", "A3B", "AB3", "A2B2",
                                          "tan_deg", "log", "sqrt", "boxcox"};

TraceResult trace(const TraceData& d, const TraceOptions& o = {}) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(kFamily, d.factors), o);
}
std::uint64_t n_seeds(std::uint64_t n) { return granum::test::reduced_size() ? std::max<std::uint64_t>(2, n / 25) : n; }

// The paper's design: 13 runs x 4 replicate observations (one data row per run, as wide replicate columns), sigma
// 0.5, the declared quadratic true; `shift` added to all four observations of the run at design point `point`
// (0..3 factorial, 4..7 axial in the CCD's standard order).
robust::Spec bad_run(int point, double shift) {
  const Eigen::MatrixXd c = synth::ccd_coded();
  const double ca = c(point, 0), cb = c(point, 1);
  robust::Spec s;
  s.replicates = 4;
  s.rows = true;
  s.mean = [=](double a, double b) { return synth::quadratic(a, b) + (a == ca && b == cb ? shift : 0.0); };
  return s;
}

bool is_corner(const TraceResult& r, int condition, int corner) {
  const Eigen::MatrixXd c = synth::ccd_coded();
  const Eigen::VectorXd& x = r.per_condition[static_cast<std::size_t>(condition)].x;
  return std::abs(x(0) - (0.30 + 0.15 * c(corner, 0))) < 1e-12 && std::abs(x(1) - (0.30 + 0.15 * c(corner, 1))) < 1e-12;
}
}  // namespace

#define RATE_CHECK(...) \
  if (!granum::test::reduced_size()) CHECK(__VA_ARGS__)

TEST_CASE("a whole bad run is named as an outlying condition, to be re-run, and no effect is fitted to it", "[trace][robust][bad_run]") {
  // Shift +4 on all 4 observations of one factorial run (the corner rotates with the seed): 8 sigma on each
  // observation, 16 on the run mean, t ~ 13 on the mean's deletion residual. The observation-level test names one
  // of its observations in ~14 % of sets. Detection: the shifted run is the first outlying condition in >= 80 of
  // 100 sets (the target; seen 99: in one set the spread test takes the rows for sub-samples and the 13 run means
  // leave 4 df of pure error); the report then names it with the advice to re-run it (trace.json and Markdown),
  // the unexplained-discrepancy advice does not say "add runs near these conditions", and nothing is added (<= 5;
  // seen 0). Without the condition-level test the run is never named: the hole this test closes.
  const int seeds = 100;
  TraceOptions off;
  off.condition_outliers = false;
  int named = 0, advised = 0, add_runs_near = 0, added = 0, named_without = 0, observation = 0;
  for (std::uint64_t seed = 6000; seed < 6000 + n_seeds(seeds); ++seed) {
    const int corner = static_cast<int>(seed % 4);
    const auto d = robust::generate(seed, bad_run(corner, 4.0));
    const auto r = trace(d);
    const bool first = !r.outlying_conditions.empty() && is_corner(r, r.outlying_conditions.front().condition, corner);
    named += first;
    for (const auto& o : r.outliers) observation += is_corner(r, o.condition, corner);
    if (first) {
      // Named in trace.json (condition, one run, re-run advice) and in the Markdown report.
      const auto j = trace_to_json(r);
      const auto& oc = j["outlying_conditions"][0];
      const auto& x = r.per_condition[static_cast<std::size_t>(r.outlying_conditions.front().condition)].x;
      const std::string& advice = r.outlying_conditions.front().advice;
      advised += oc["condition"]["A"].get<double>() == x(0) && oc["condition"]["B"].get<double>() == x(1) &&
                 oc["runs"] == 1 && advice.find("re-run it") != std::string::npos &&
                 trace_to_markdown(r).find(advice) != std::string::npos;
      add_runs_near += r.unexplained.advice.find("add runs near") != std::string::npos;
    }
    added += r.added.has_value();
    named_without += !trace(d, off).outlying_conditions.empty();
  }
  WARN("bad run (+4 on one factorial run, 4 obs): named first " << named << "/" << seeds << ", re-run advised "
       << advised << ", 'add runs near' advised " << add_runs_near << ", added " << added << "; without the "
       << "condition test named " << named_without << "; observations of it named " << observation);
  RATE_CHECK(named >= 80);
  RATE_CHECK(advised == named);
  RATE_CHECK(add_runs_near == 0);
  RATE_CHECK(added <= 5);
  RATE_CHECK(named_without == 0);
}

TEST_CASE("a bad axial run: an effect fitted to it comes with the run to re-run", "[trace][robust][bad_run]") {
  // Shift +4 on the 4 observations of the axial run (+2, 0). On a 13-run CCD a cubic or quartic term in A rests on
  // that one axial condition, and so does a bad run there: with the candidate on, the condition is no longer
  // testable (its prediction from the other conditions is an extrapolation), so the data cannot refuse the term.
  // Whenever a term is added, the report must name the outlying condition to be re-run, saying whether its evidence
  // rests on it (every time; seen 77 added, of which 1 whose evidence holds without it; 33 without the condition
  // test and then without a warning). When nothing
  // is added the run is named as outlying in >= 80 % of those sets (seen 70 of 71).
  const int seeds = 100;
  TraceOptions off;
  off.condition_outliers = false;
  int added = 0, flagged_rest = 0, not_added = 0, named = 0, added_without = 0;
  for (std::uint64_t seed = 6200; seed < 6200 + n_seeds(seeds); ++seed) {
    const auto d = robust::generate(seed, bad_run(5, 4.0));
    const auto r = trace(d);
    added_without += trace(d, off).added.has_value();
    if (r.added) {
      ++added;
      flagged_rest += std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
        // "rests on the condition ...", or, when the evidence holds without it, "the condition ... is outlying".
        return w.find("condition A = 0.6, B = 0.3") != std::string::npos && w.find("re-run") != std::string::npos;
      });
    } else {
      ++not_added;
      named += !r.outlying_conditions.empty() && std::abs(r.per_condition[static_cast<std::size_t>(
                                                     r.outlying_conditions.front().condition)].x(0) - 0.6) < 1e-12;
    }
  }
  WARN("bad axial run: added " << added << " (flagged as resting on it " << flagged_rest << "; without the condition "
       << "test added " << added_without << ", unflagged); not added " << not_added << ", of which the run named " << named);
  RATE_CHECK(flagged_rest == added);
  RATE_CHECK(named >= 8 * not_added / 10);
}

TEST_CASE("outlying conditions: false alarms on clean data stay at the test's level", "[trace][robust][bad_run][null]") {
  // The same design without a shift. Under the declared model each condition's first-step t is exactly t on the
  // pure-error df, and Bonferroni over the 9 conditions (the 5 centre runs share one) bounds the family-wise rate by
  // alpha = 5 %. Bound: 16 of 200 (8 %; P(Bin(200, .05) >= 17) = 0.024). Seen 6.
  const int seeds = 200;
  int flagged = 0, added = 0;
  for (std::uint64_t seed = 7000; seed < 7000 + n_seeds(seeds); ++seed) {
    const auto r = trace(robust::generate(seed, bad_run(0, 0.0)));
    flagged += !r.outlying_conditions.empty();
    added += r.added.has_value();
  }
  WARN("clean, 4 obs/run: a condition named outlying in " << flagged << "/" << seeds << ", added " << added);
  RATE_CHECK(flagged <= 16);
}

TEST_CASE("outlying conditions: a real effect spread over many conditions is still added", "[trace][robust][bad_run]") {
  // A missing A3 (0.6 coded) moves every axial and factorial condition a little: not a bad run. It must still be
  // added (the condition test of the A3 model is clean), in >= 38 of 40 sets as in test_trace_synthetic.cpp.
  robust::Spec s;
  s.replicates = 4;
  s.mean = [](double a, double b) { return synth::quadratic(a, b) + 0.6 * a * a * a; };
  int added = 0;
  for (std::uint64_t seed = 7500; seed < 7500 + n_seeds(40); ++seed) {
    const auto r = trace(robust::generate(seed, s));
    added += r.added && *r.added == "A3";
  }
  WARN("A3 0.6 with the condition test: added " << added << "/40");
  RATE_CHECK(added >= 38);
}

}  // namespace test_trace_outlying_condition_cases
