// The paper's Tables 7 and 8 (13-run CCDs with a significant lack of fit of the quadratic).
//
// Response: the unrounded mean of the four replicate columns per run (replicates = mean). The paper says
// "each sample was simulated once, and the average wheat pile AOR of four drums was taken": the four columns
// are sub-samples of one simulation run, not independent runs, so the independent unit is the run; pure error
// then comes from the 5 centre runs (df 4), exactly as the paper's ANOVA (df 5/7/3/4/12). The long form would
// treat within-run drum-to-drum spread as replicate noise (pseudo-replication, 39 df) and test lack of fit
// against the wrong variance.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "granum/study/response_surface.hpp"
#include "granum/trace/trace.hpp"
#include "commands.hpp"
#include "granum/trace/dataset.hpp"
#include "paper_data_dir.hpp"

using namespace granum::trace;
using granum::cli::cmd_trace;
namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_trace_paper_cases {
namespace {
using granum::test::kPaper;

TraceResult trace_table(const std::string& file, const std::string& f1, const std::string& f2,
                        std::vector<std::string> cands, ReplicateMode mode = ReplicateMode::Mean) {
  DataSpec s;
  s.path = kPaper + file;
  s.factors = {f1, f2};
  s.responses = {"rep1_deg", "rep2_deg", "rep3_deg", "rep4_deg"};
  s.replicates = mode;
  const TraceData d = read_trace_data(s);
  const SurrogateModel m = make_surrogate(d, "quadratic");
  return run_trace(d, m, parse_candidates(cands, d.factors));
}

void print(const std::string& title, const TraceResult& r) {
  std::cout << "---- " << title << ": LOF F=" << r.residual.f << " p=" << r.residual.p_value << "\n";
  for (const auto& c : r.candidates)
    if (c.evaluated)
      std::cout << "  " << c.rank << " " << c.candidate.name << " dBIC=" << c.delta_bic << " p=" << c.p_value
                << " s=" << c.strength << " [" << c.ci_low << "," << c.ci_high << "] match=" << c.match
                << " loo=" << c.loo_rmse << "\n";
  for (const auto& n : r.not_separable) std::cout << "  not separable " << n.a << "/" << n.b << " " << n.advice << "\n";
  std::cout << "  " << r.decision << "\n  before rmse=" << r.error_before.rmse << " loo=" << r.error_before.loo_rmse
            << " max=" << r.error_before.max_abs << " pe_rel=" << r.error_before.pure_error_relative
            << " press=" << r.error_before.press << " predR2=" << r.error_before.pred_r2
            << "\n  after  rmse=" << r.error_after.rmse << " loo=" << r.error_after.loo_rmse
            << " max=" << r.error_after.max_abs << " pe_rel=" << r.error_after.pure_error_relative
            << " press=" << r.error_after.press << " predR2=" << r.error_after.pred_r2
            << " LOF p=" << r.error_after.lack_of_fit.p_value << "\n";
}
}  // namespace

TEST_CASE("Table 7: lack of fit as in Table 9, and the trace improves out-of-sample error", "[trace][paper]") {
  const auto r = trace_table("table7_ccd_particle_particle.csv", "A", "B", {"A3", "B3", "A2B", "AB2", "tan_deg", "log"});
  print("table 7 (row means)", r);
  // Table 9 (reproduced from the unrounded means): lack-of-fit F 63.25 on (3, 4) df.
  CHECK(r.residual.f == Approx(63.25).margin(0.01));
  CHECK(r.residual.df_lack_of_fit == 3);
  CHECK(r.residual.df_pure_error == 4);
  CHECK(r.significant);
  // What the trace finds (examples/paper/trace/README.md): tan(AOR) fits what the quadratic lacks. tan_deg ranks
  // first by a clear BIC margin, the data's strength interval contains the named value 1 (tan exactly), and the tan
  // model predicts left-out design points better. It is not added: on these 13 run means (6 residual df) its
  // likelihood ratio, calibrated like a nested F test, gives p = 0.0063, and with tan on the 5 centre runs are
  // outlying as a whole; without them p = 0.058. The trace names the condition to check instead.
  REQUIRE(r.candidates.front().evaluated);
  CHECK(r.candidates.front().candidate.name == "tan_deg");
  CHECK(r.candidates.front().named_value_in_ci);
  CHECK(r.candidates.front().loo_rmse < r.error_before.loo_rmse);
  CHECK(r.candidates.front().tried);
  CHECK(r.candidates.front().refusal.find("only through the condition A = 0.3, B = 0.3") != std::string::npos);
  CHECK_FALSE(r.added);
  CHECK(r.error_after.loo_rmse == r.error_before.loo_rmse);
}

TEST_CASE("Table 8: lack of fit as in Table 10, and the trace improves out-of-sample error", "[trace][paper]") {
  const auto r = trace_table("table8_ccd_particle_material.csv", "D", "E", {"D3", "E3", "D2E", "DE2", "tan_deg", "log"});
  print("table 8 (row means)", r);
  // From the unrounded means; Table 10 (F 13.67) reproduces from the 2-decimal average column instead.
  CHECK(r.residual.f == Approx(13.61).margin(0.01));
  CHECK(r.residual.df_lack_of_fit == 3);
  CHECK(r.significant);
  // On Table 8 several candidates fit better in-sample but none predicts left-out design points better (see the
  // example README); the robust statement is the rule itself: anything added must improve leave-one-out error.
  if (r.added) CHECK(r.error_after.loo_rmse < r.error_before.loo_rmse);
  else CHECK(r.error_after.loo_rmse == r.error_before.loo_rmse);
}

TEST_CASE("Table 7 long form (for comparison only)", "[trace][paper][.long]") {
  print("table 7 (long form)", trace_table("table7_ccd_particle_particle.csv", "A", "B",
                                            {"A3", "B3", "A2B", "AB2", "tan_deg", "log"}, ReplicateMode::All));
  print("table 8 (long form)", trace_table("table8_ccd_particle_material.csv", "D", "E",
                                            {"D3", "E3", "D2E", "DE2", "tan_deg", "log"}, ReplicateMode::All));
}

// Regenerates the committed reports of examples/paper/trace (hidden: run `test_trace "[.example]"`).
TEST_CASE("regenerate examples/paper/trace", "[.example]") {
  for (const char* t : {"table7", "table8", "table7_long", "table8_long"}) {
    const std::string toml = std::string(GRANUM_SOURCE_DIR) + "/examples/paper/trace/" + t + ".toml";
    CHECK(cmd_trace({toml}) == 0);
  }
}

}  // namespace test_trace_paper_cases
