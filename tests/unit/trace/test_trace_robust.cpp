// "A trace that does not fool itself": each robustness behaviour against a known truth, with its error
// rate measured over many seeds. Bounds are binomial: for a procedure whose rate is exactly p the bound is
// exceeded with the probability stated next to it (seeds are fixed, so every outcome is deterministic).
// GRANUM_TEST_REDUCED=1 (the sanitizer pass): 1/25 of the seeds walk the same code and the rate bounds are not
// asserted (they need the full count; the Release suite asserts them).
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
namespace test_trace_robust_cases {
namespace {
// The family used by most tests: 9 polynomial terms, the named transforms and free Box-Cox.
const std::vector<std::string> kMany = {"A3", "B3", "A2B", "AB2", "A4", "B4", "A3B", "AB3", "A2B2",
                                        "tan_deg", "log", "sqrt", "boxcox"};

TraceResult trace(const TraceData& d, const std::vector<std::string>& cands, const TraceOptions& o = {}) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(cands, d.factors), o);
}
bool added(const TraceResult& r, const std::string& name) { return r.added && *r.added == name; }
// Number of seeds of a rate test: all of them, or 1/25 (at least 2) at reduced size.
std::uint64_t n_seeds(std::uint64_t n) { return granum::test::reduced_size() ? std::max<std::uint64_t>(2, n / 25) : n; }
}  // namespace

// A bound on a rate over many seeds: asserted at full size only.
#define RATE_CHECK(...) \
  if (!granum::test::reduced_size()) CHECK(__VA_ARGS__)

TEST_CASE("clean data: 500 datasets from the declared model, the trace adds nothing in >= 94 %", "[trace][robust][null]") {
  // The declared quadratic is true, noise only (independent observations, 3 per run in one data row each, so the
  // pseudo-replication spread test runs too). 13 candidates plus drift: the family the Holm correction guards.
  // False positive = anything added. Bound 30 of 500 (6 %). Under the null the lack-of-fit gate flags 5 %, and a
  // flagged set still needs a Holm-significant, LOO-improving, deletion-robust candidate.
  int flagged = 0, add = 0, pseudo = 0, hetero = 0, outlier = 0, unexplained = 0, confounded = 0;
  robust::Spec s;
  s.rows = true;
  std::vector<std::string> cands = kMany;
  cands.push_back("drift");
  for (std::uint64_t seed = 5000; seed < 5000 + n_seeds(500); ++seed) {
    const auto r = trace(robust::generate(seed, s), cands);
    flagged += r.significant;
    add += r.added.has_value();
    pseudo += r.pseudo_replication.detected;
    hetero += r.heteroscedasticity.detected;
    outlier += !r.outliers.empty();
    unexplained += r.unexplained.present;
    confounded += r.attribution == "confounded";
  }
  WARN("clean 500: flagged " << flagged << ", added " << add << ", pseudo-replication " << pseudo
                              << ", heteroscedastic " << hetero << ", outlier named " << outlier << ", unexplained "
                              << unexplained << ", refused as confounded " << confounded);
  RATE_CHECK(add <= 30);
  // Each check is a level-alpha test under this null; 40 of 500 is 8 % (P(Bin(500, .05) > 40) = 0.0097).
  RATE_CHECK(flagged <= 40);
  RATE_CHECK(hetero <= 40);
  RATE_CHECK(outlier <= 40);
  RATE_CHECK(unexplained <= 40);
  RATE_CHECK(pseudo <= 12);  // alpha 1 %: P(Bin(500, .01) > 12) = 0.0053
}

TEST_CASE("score screen: many candidates screened, only the strongest refitted, the planted one found", "[trace][robust][screen]") {
  // A planted A3 (0.8 coded, sigma 0.5) among 13 candidates (A3B and AB3 are aliased on the CCD: 11 screened);
  // joint refits limited to the 5 best score statistics (log, sqrt and boxcox are one family at its off value and
  // share a score, A3 and AB2 are not separable and share one too). True positive: A3 added in >= 38 of 40 (the
  // A3 evidence of a 13-run CCD rests on its two axial A runs, so the deletion check needs a clear effect).
  TraceOptions o;
  o.confirm_max = 5;
  robust::Spec s;
  s.mean = [](double a, double b) { return synth::quadratic(a, b) + 0.8 * a * a * a; };
  int found = 0, refit_ok = 0, top3 = 0;
  for (std::uint64_t seed = 100; seed < 100 + n_seeds(40); ++seed) {
    const auto r = trace(robust::generate(seed, s), kMany, o);
    found += added(r, "A3");
    refit_ok += r.refitted <= 5 && r.screened == 11;
    for (const auto& c : r.candidates)
      if (c.candidate.name == "A3") top3 += c.evaluated;
  }
  WARN("screen: A3 added " << found << "/40, refits <= 5 in " << refit_ok << ", A3 among the refitted " << top3);
  RATE_CHECK(found >= 38);
  RATE_CHECK(refit_ok == 40);
  RATE_CHECK(top3 >= 39);
}

TEST_CASE("influence: one gross outlier is named and does not get an effect added", "[trace][robust][influence]") {
  // Truth: the declared quadratic, one observation per run; the run at the axial point (A, B) = (+2, 0) coded is
  // shifted by +5 (10 sigma). Without the deletion check A3 absorbs it in ~20 % of datasets; with it nothing is
  // added in >= 94 %. Naming: with 3 observations per run the shifted observation must be named first in >= 90 %
  // (with one observation per run a high-leverage axial run hides part of its shift in the fit).
  robust::Spec s;
  s.replicates = 1;
  s.outlier_run = 5;
  s.outlier_shift = 5.0;
  TraceOptions off;
  off.influence_check = false;
  int named = 0, add = 0, add_unchecked = 0, flagged = 0, other_named = 0;
  const int seeds = 100;
  for (std::uint64_t seed = 700; seed < 700 + n_seeds(seeds); ++seed) {
    const auto d = robust::generate(seed, s);
    const auto r = trace(d, kMany);
    const int bad = robust::outlier_index(d, 5);
    flagged += r.significant;
    named += !r.outliers.empty() && r.outliers.front().observation == bad;
    for (const auto& o : r.outliers) other_named += o.observation != bad;
    add += r.added.has_value();
    add_unchecked += trace(d, kMany, off).added.has_value();
  }
  WARN("outlier: flagged " << flagged << ", named " << named << "/" << seeds << ", other runs named " << other_named
                           << ", added " << add << " (without the deletion check " << add_unchecked << ")");
  RATE_CHECK(add <= 6);
  RATE_CHECK(add_unchecked >= 10);  // the failure the check prevents
  robust::Spec three = s;
  three.replicates = 3;
  int named3 = 0, other3 = 0;
  for (std::uint64_t seed = 700; seed < 700 + n_seeds(seeds); ++seed) {
    const auto d = robust::generate(seed, three);
    const auto r = trace(d, kMany);
    const int bad = robust::outlier_index(d, 5);
    named3 += !r.outliers.empty() && r.outliers.front().observation == bad;
    for (const auto& o : r.outliers) other3 += o.observation != bad;
  }
  WARN("outlier, 3 observations per run: named " << named3 << "/" << seeds << ", other observations named " << other3);
  RATE_CHECK(named3 >= 90);
  RATE_CHECK(other3 <= 10);
}

TEST_CASE("confounding: a covariate nearly equal to a declared factor is refused and the separating run named", "[trace][robust][confounded]") {
  // W follows A (W = a + 0.05 a^3 + small noise, coded): W has NO effect, the truth is a missing A^3 (0.6).
  // Because W is A plus a trace of A^3, its signature matches the A^3 residual and without the rule W would be
  // added with a strength ~12. VIF(W) ~ 100: the trace must refuse (attribution "confounded") and name a run that
  // sets W against A. Control (true positive): W independent of A (W ~ b^3/8 + noise, VIF ~ 5) with a real
  // effect is added (A2B is left out of that list: on the CCD it is not separable from b^3).
  robust::Spec s;
  s.mean = [](double a, double b) { return synth::quadratic(a, b) + 0.6 * a * a * a; };
  s.covariate = [](double a, double, std::mt19937_64& rng) { return a + 0.05 * a * a * a + 0.02 * synth::gauss(rng); };
  int refused = 0, wrongly_added = 0, named_ok = 0;
  const int seeds = 40;
  for (std::uint64_t seed = 900; seed < 900 + n_seeds(seeds); ++seed) {
    const auto r = trace(robust::generate(seed, s), {"covariate:W", "B3", "A2B"});
    refused += r.attribution == "confounded";
    wrongly_added += added(r, "covariate:W");
    for (const auto& c : r.confounded)
      if (c.candidate == "covariate:W" && c.has_condition && c.vif >= 10) {
        // The separating run sets W against A: W at an extreme of the opposite sign to A's coded value.
        const double a = (c.condition(0) - 0.30) / 0.15;
        named_ok += a != 0 && (c.column_value > 0) != (a > 0);
      }
  }
  WARN("confounded: refused " << refused << "/" << seeds << ", W added " << wrongly_added << ", separating run ok "
                              << named_ok);
  RATE_CHECK(refused >= 38);
  RATE_CHECK(wrongly_added == 0);
  RATE_CHECK(named_ok >= 38);

  robust::Spec t;
  t.covariate = [](double, double b, std::mt19937_64& rng) { return b * b * b / 8 + 0.05 * synth::gauss(rng); };
  t.covariate_effect = 4.0;
  int found = 0;
  for (std::uint64_t seed = 950; seed < 950 + n_seeds(seeds); ++seed)
    found += added(trace(robust::generate(seed, t), {"covariate:W", "A3", "AB2"}), "covariate:W");
  WARN("not confounded: W added " << found << "/" << seeds);
  RATE_CHECK(found >= 36);
}

TEST_CASE("pseudo-replication: sub-samples of one run are detected and averaged", "[trace][robust][pseudo]") {
  // Truth: the declared quadratic; each run has a random effect (sd 0.5) and 3 sub-samples with tiny spread
  // (sd 0.05). Tested against the within-run spread, lack of fit is "significant" almost always. Detection by
  // declared run ids (always) or by the spread of data rows (F test at 1 %), then the trace works on run means:
  // added in <= 6 % of 100 datasets either way. True positive: a planted A3 (1.5: on 13 run means the deletion
  // check needs a clear effect) is still found on run means.
  robust::Spec s;
  s.run_sd = 0.5;
  s.sd = [](double, double) { return 0.05; };
  TraceOptions off;
  off.detect_pseudo_replication = false;
  const int seeds = 100;
  int ids_detected = 0, ids_added = 0, rows_detected = 0, rows_added = 0, naive_flagged = 0, naive_added = 0;
  for (std::uint64_t seed = 1200; seed < 1200 + n_seeds(seeds); ++seed) {
    robust::Spec a = s;
    a.run_ids = true;
    const auto ra = trace(robust::generate(seed, a), kMany);
    ids_detected += ra.pseudo_replication.detected && ra.pseudo_replication.reason == "run_id";
    ids_added += ra.added.has_value();
    robust::Spec b = s;
    b.rows = true;
    const auto d = robust::generate(seed, b);
    const auto rb = trace(d, kMany);
    rows_detected += rb.pseudo_replication.detected && rb.pseudo_replication.reason == "spread";
    rows_added += rb.added.has_value();
    const auto rn = trace(d, kMany, off);
    naive_flagged += rn.significant;
    naive_added += rn.added.has_value();
  }
  WARN("pseudo-replication: run ids detected " << ids_detected << ", added " << ids_added << "; rows detected "
                                               << rows_detected << ", added " << rows_added << "; undetected: flagged "
                                               << naive_flagged << ", added " << naive_added << " of " << seeds);
  RATE_CHECK(ids_detected == seeds);
  RATE_CHECK(rows_detected >= 95);
  RATE_CHECK(ids_added <= 6);
  RATE_CHECK(rows_added <= 6);
  RATE_CHECK(naive_flagged >= 60);
  RATE_CHECK(naive_added >= 10);  // the failure the detection prevents

  robust::Spec p = s;
  p.rows = true;
  p.mean = [](double a, double b) { return synth::quadratic(a, b) + 1.5 * a * a * a; };
  int found = 0;
  for (std::uint64_t seed = 1400; seed < 1400 + n_seeds(40); ++seed) {
    const auto r = trace(robust::generate(seed, p), kMany);
    found += r.pseudo_replication.averaged && r.n == 13 && added(r, "A3");
  }
  WARN("pseudo-replication with a planted A3: found on run means " << found << "/40");
  RATE_CHECK(found >= 32);
}

TEST_CASE("heteroscedastic noise is reported, not mistaken for a missing mean effect", "[trace][robust][hetero]") {
  // Truth: the declared quadratic; noise sd 0.3 exp(0.5 (a^2 + b^2)) (coded): 0.3 at the centre, 0.8 on the
  // factorial, 2.2 on the axial points; 6 observations per run. The pooled pure error is dominated by the quiet
  // centre (29 of 69 df), so the unweighted lack-of-fit test flags more than 5 % and every flag becomes a claimed
  // mean effect (an added candidate or an "unexplained discrepancy"). The trace must detect the heteroscedasticity,
  // gate on the weighted test, and claim a mean effect in <= 6 % of 200 datasets. True positive: a planted A3 (1.0)
  // is still added in most datasets.
  robust::Spec s;
  s.replicates = 6;
  s.sd = [](double a, double b) { return 0.3 * std::exp(0.5 * (a * a + b * b)); };
  TraceOptions off;
  off.fit_weights = false;
  const int seeds = 200;
  int detected = 0, claims = 0, claims_unweighted = 0, add = 0;
  for (std::uint64_t seed = 2000; seed < 2000 + n_seeds(seeds); ++seed) {
    const auto d = robust::generate(seed, s);
    const auto r = trace(d, kMany);
    detected += r.heteroscedasticity.detected;
    claims += r.added.has_value() || r.unexplained.present;
    add += r.added.has_value();
    const auto u = trace(d, kMany, off);
    claims_unweighted += u.added.has_value() || u.unexplained.present;
  }
  WARN("heteroscedastic: detected " << detected << "/" << seeds << ", mean effect claimed " << claims << " (added "
                                    << add << "; unweighted gate " << claims_unweighted << ")");
  RATE_CHECK(detected >= 190);
  RATE_CHECK(claims <= 12);
  RATE_CHECK(claims < claims_unweighted);

  robust::Spec p = s;
  p.mean = [](double a, double b) { return synth::quadratic(a, b) + 1.0 * a * a * a; };
  int found = 0;
  for (std::uint64_t seed = 2400; seed < 2400 + n_seeds(40); ++seed) found += added(trace(robust::generate(seed, p), kMany), "A3");
  WARN("heteroscedastic with a planted A3: added " << found << "/40");
  RATE_CHECK(found >= 30);

  // Homoscedastic noise with 6 observations per run: the Brown-Forsythe test keeps its level (bound 8 %).
  robust::Spec q;
  q.replicates = 6;
  int false_alarm = 0;
  for (std::uint64_t seed = 2500; seed < 2500 + n_seeds(200); ++seed) false_alarm += trace(robust::generate(seed, q), {"A3"}).heteroscedasticity.detected;
  WARN("homoscedastic: heteroscedasticity reported " << false_alarm << "/200");
  RATE_CHECK(false_alarm <= 16);
}

TEST_CASE("unexplained discrepancy: a local bump no candidate describes is reported with its place", "[trace][robust][unexplained]") {
  // Truth: the declared quadratic plus a bump of +3 (6 sigma) at the factorial corner (+1, +1) coded only. No
  // candidate is a bump; the trace must not force one (added in <= 10 %), must report an unexplained discrepancy
  // in >= 90 % and put the corner first among the places in >= 90 %.
  robust::Spec s;
  s.mean = [](double a, double b) { return synth::quadratic(a, b) + (a == 1 && b == 1 ? 3.0 : 0.0); };
  const int seeds = 100;
  int present = 0, at_corner = 0, add = 0;
  for (std::uint64_t seed = 3000; seed < 3000 + n_seeds(seeds); ++seed) {
    const auto r = trace(robust::generate(seed, s), {"A3", "B3", "A2B", "AB2", "tan_deg", "log"});
    add += r.added.has_value();
    if (!r.unexplained.present || r.unexplained.where.empty()) continue;
    ++present;
    const auto& w = r.unexplained.where.front();
    at_corner += std::abs(w.x(0) - 0.45) < 1e-9 && std::abs(w.x(1) - 0.45) < 1e-9;
  }
  WARN("bump: unexplained reported " << present << "/" << seeds << ", corner first " << at_corner << ", added " << add);
  RATE_CHECK(present >= 90);
  RATE_CHECK(at_corner >= 90);
  RATE_CHECK(add <= 10);
}

TEST_CASE("every robustness result is in trace.json and the Markdown report", "[trace][robust][report]") {
  robust::Spec s;
  s.rows = true;
  s.outlier_run = 5;
  s.outlier_shift = 5.0;
  s.mean = [](double a, double b) { return synth::quadratic(a, b) + (a == 1 && b == 1 ? 3.0 : 0.0); };
  const auto r = trace(robust::generate(3001, s), {"A3", "B3", "tan_deg"});
  const auto j = trace_to_json(r);
  for (const char* k : {"screen", "confounded", "pseudo_replication", "heteroscedasticity", "influence", "outliers",
                        "unexplained"})
    CHECK(j.contains(k));
  for (const auto& e : j["ranking"])
    for (const char* k : {"screen", "p_holm", "vif", "max_cos_declared"}) CHECK(e.contains(k));
  const std::string md = trace_to_markdown(r);
  for (const char* k : {"Pseudo-replication", "Heteroscedasticity", "Outlying runs", "p adj."})
    CHECK(md.find(k) != std::string::npos);
  if (r.unexplained.present) CHECK(md.find("Unexplained discrepancy") != std::string::npos);
}

}  // namespace test_trace_robust_cases
