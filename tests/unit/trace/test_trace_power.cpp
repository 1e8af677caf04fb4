// Power against a small missing cubic term and the false-positive rate on null data, on the paper's design and
// candidate list (examples/paper/trace): the 13-run CCD, 4 replicate observations per run (one data row each, as
// wide replicate columns), sigma 0.5, candidates A3, B3, A2B, AB2, tan_deg, log. Targets: the planted cubic
// 0.3 sigma a^3 (coded) is added in >= 60 % of sets, and null data get anything added in <= 6 %. Seeds are fixed,
// so every outcome is deterministic. GRANUM_TEST_REDUCED=1: 1/5 of the seeds with looser bounds (power >= 50 %,
// false positives <= 10 %); the lack-of-fit gate fails the power bound at either size. Full-size counts, also for
// a larger family (9 polynomial terms, the named transforms, free Box-Cox, drift): benchmarks/trace_rates.sh runs
// the hidden "[.rates]" cases below.
#include <catch2/catch.hpp>

#include "reduced_size.hpp"

#include <cstdlib>
#include <string>

#include "granum/trace/trace.hpp"
#include "robust_synthetic.hpp"

using namespace granum::trace;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_power_cases {
namespace {
const std::vector<std::string> kPaper = {"A3", "B3", "A2B", "AB2", "tan_deg", "log"};
const std::vector<std::string> kLarge = {"A3", "B3", "A2B", "AB2", "A4", "B4", "A3B", "AB3", "A2B2",
                                         "tan_deg", "log", "sqrt", "boxcox", "drift"};

bool reduced() { return granum::test::reduced_size(); }

// The cubic is found when A3 or AB2 is added: the two are aliases on this design (the same column once the
// quadratic is fitted), so the data cannot say which; either is the planted effect.
struct Rates {
  int sets = 0, cubic = 0, other = 0;
};
Rates rates(std::uint64_t first, int sets, double cubic, const std::vector<std::string>& family = kPaper) {
  robust::Spec s;
  s.replicates = 4;
  s.rows = true;
  s.mean = [cubic](double a, double b) { return synth::quadratic(a, b) + cubic * a * a * a; };
  Rates r;
  for (std::uint64_t seed = first; seed < first + static_cast<std::uint64_t>(sets); ++seed) {
    const auto d = robust::generate(seed, s);
    const auto t = run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(family, d.factors));
    ++r.sets;
    if (t.added && (*t.added == "A3" || *t.added == "AB2")) ++r.cubic;
    else if (t.added) ++r.other;
  }
  return r;
}
int env_sets(int fallback) {
  const char* e = std::getenv("GRANUM_TRACE_RATE_SETS");
  return e ? std::max(1, std::atoi(e)) : fallback;
}
constexpr double kCubic = 0.3 * 0.5;  // 0.3 sigma per coded unit cubed
}  // namespace

TEST_CASE("power: a cubic of 0.3 sigma is added in >= 60 % of sets", "[trace][power]") {
  const int sets = reduced() ? 20 : 100;
  const Rates r = rates(20000, sets, kCubic);
  WARN("cubic 0.3 sigma a^3: added " << r.cubic << "/" << r.sets << " (another candidate " << r.other << ")");
  if (reduced()) CHECK(r.cubic >= 10);
  else CHECK(r.cubic >= 60);
}

TEST_CASE("power: null data get a candidate added in <= 6 % of sets", "[trace][power][null]") {
  const int sets = reduced() ? 30 : 200;
  const Rates r = rates(30000, sets, 0.0);
  WARN("null: added " << r.cubic + r.other << "/" << r.sets);
  if (reduced()) CHECK(r.cubic + r.other <= 3);
  else CHECK(r.cubic + r.other <= 12);
}

// Full-size measurements (hidden; benchmarks/trace_rates.sh): GRANUM_TRACE_RATE_SETS sets each (default 400), on
// seeds disjoint from the ctest ones.
TEST_CASE("rates: power at 0.3 sigma, full size", "[.rates]") {
  const int sets = env_sets(400);
  const Rates r = rates(40000, sets, kCubic);
  WARN("RATE power, paper candidates, cubic 0.3 sigma, seeds 40000+: added " << r.cubic << "/" << r.sets
       << ", another candidate " << r.other);
  const Rates l = rates(40000, sets, kCubic, kLarge);
  WARN("RATE power, 14 candidates, cubic 0.3 sigma, seeds 40000+: added " << l.cubic << "/" << l.sets
       << ", another candidate " << l.other);
}

TEST_CASE("rates: false positives on null data, full size", "[.rates]") {
  const int sets = env_sets(400);
  const Rates r = rates(50000, sets, 0.0);
  WARN("RATE null, paper candidates, seeds 50000+: added " << r.cubic + r.other << "/" << r.sets);
  const Rates l = rates(50000, sets, 0.0, kLarge);
  WARN("RATE null, 14 candidates, seeds 50000+: added " << l.cubic + l.other << "/" << l.sets);
}

}  // namespace test_trace_power_cases
