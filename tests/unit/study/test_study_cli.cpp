// The `granum study` command line, called in-process: JSON contract and exit codes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "granum/io/json_file.hpp"
#include <unistd.h>

#include "commands.hpp"
#include "cli_test_helpers.hpp"
#include "paper_data_dir.hpp"

using granum::cli::cmd_study;
namespace fs = std::filesystem;

namespace {
using granum::test::kPaper;
fs::path study_cli_temp_dir() { return granum::test::cli_temp_dir("granum_study_cli_test_"); }
using granum::test::Capture;
double anova(const nlohmann::json& j, const std::string& source, const char* key) {
  for (const auto& r : j["anova"])
    if (r["source"] == source) return r[key].get<double>();
  FAIL("no ANOVA row " << source);
  return 0;
}
}  // namespace

TEST_CASE("study fit: Table 9 through the CLI, JSON contract, plots", "[cli][paper]") {
  Capture cap;
  const fs::path d = study_cli_temp_dir();
  const std::string out = (d / "t7.json").string();
  REQUIRE(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                         "rep1_deg,rep2_deg,rep3_deg,rep4_deg", "--model", "quadratic", "--coded-low", "A=0.15,B=0.15",
                         "--coded-high", "A=0.45,B=0.45", "--json", out, "--plot-dir", (d / "plots").string(),
                         "--csv", (d / "anova.csv").string()}) == 0);
  const auto j = granum::io::read_json(out);
  for (const char* k : {"coefficients_coded", "coefficients_actual", "anova", "r2", "adj_r2", "pred_r2", "press",
                        "adeq_precision", "cv_percent", "std_dev", "mean", "factors", "coding", "terms"})
    CHECK(j.contains(k));
  CHECK(j["coefficients_coded"]["A"].get<double>() == Approx(10.2010).margin(5e-5));
  CHECK(j["coefficients_coded"]["Intercept"].get<double>() == Approx(47.5541).margin(5e-5));
  CHECK(anova(j, "Model", "ss") == Approx(1483.40).margin(0.005));
  CHECK(anova(j, "Lack of Fit", "f") == Approx(63.25).margin(0.005));
  CHECK(j["adeq_precision"].get<double>() == Approx(66.77).margin(0.005));
  const std::vector<std::string> sources{"Model", "A", "B", "AB", "A2", "B2", "Residual", "Lack of Fit", "Pure Error", "Cor Total"};
  REQUIRE(j["anova"].size() == sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) CHECK(j["anova"][i]["source"] == sources[i]);
  for (const char* p : {"contour.svg", "predicted_vs_actual.svg", "residuals_vs_run.svg"}) CHECK(fs::exists(d / "plots" / p));
  CHECK(fs::exists(d / "anova.csv"));

  // Auto-detected coding gives the same fit; --replicates all fits the 52 values.
  REQUIRE(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                         "rep1_deg,rep2_deg,rep3_deg,rep4_deg", "--replicates", "all", "--json", (d / "all.json").string()}) == 0);
  const auto ja = granum::io::read_json(d / "all.json");
  CHECK(ja["n"] == 52);
  CHECK(ja["coefficients_coded"]["A"].get<double>() == Approx(10.2010).margin(5e-5));  // balanced: same estimates
  CHECK(anova(ja, "Pure Error", "df") == 52 - 9);

  // Table 8 with factor names D, E: the terms carry those names.
  REQUIRE(cmd_study({"fit", kPaper + "table8_ccd_particle_material.csv", "--factors", "D,E", "--response",
                         "average_deg", "--json", (d / "t8.json").string()}) == 0);
  const auto j8 = granum::io::read_json(d / "t8.json");
  CHECK(j8["coefficients_coded"].contains("DE"));
  CHECK(j8["coefficients_coded"].contains("E2"));
  CHECK(anova(j8, "Lack of Fit", "f") == Approx(13.67).margin(0.005));
}

TEST_CASE("study optimize: solution set and unreachable targets", "[cli][paper]") {
  Capture cap;
  const fs::path d = study_cli_temp_dir();
  REQUIRE(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                         "rep1_deg,rep2_deg,rep3_deg,rep4_deg", "--json", (d / "t7.json").string()}) == 0);
  REQUIRE(cmd_study({"optimize", (d / "t7.json").string(), "--target", "36.17", "--range", "A=0:0.6,B=0:0.6",
                         "--point", "A=0.15,B=0.36", "--json", (d / "o7.json").string(), "--plot-dir", d.string()}) == 0);
  const auto o = granum::io::read_json(d / "o7.json");
  CHECK(o["best"]["desirability"].get<double>() == Approx(1.0).margin(1e-9));
  CHECK(o["best"]["predicted"].get<double>() == Approx(36.17).margin(1e-6));
  CHECK(o["reachable"] == true);
  REQUIRE(o["solutions"].size() > 20);
  double best_d = 1e9;
  for (const auto& s : o["solutions"]) {
    CHECK(s["predicted"].get<double>() == Approx(36.17).margin(1e-6));
    best_d = std::min(best_d, std::hypot(s["A"].get<double>() - 0.15, s["B"].get<double>() - 0.36));
  }
  CHECK(best_d < 0.01);  // the published optimum is (within 0.01) one of the listed solutions
  CHECK(o["point"]["distance"].get<double>() < 0.01);
  CHECK(o["solution_ranges"]["A"][1].get<double>() == Approx(0.332).margin(0.0015));
  CHECK(fs::exists(d / "optimize_contour.svg"));

  REQUIRE(cmd_study({"fit", kPaper + "table8_ccd_particle_material.csv", "--factors", "D,E", "--response",
                         "average_deg", "--json", (d / "t8.json").string()}) == 0);
  REQUIRE(cmd_study({"optimize", (d / "t8.json").string(), "--target", "61.32", "--range", "D=0:0.6,E=0:0.6",
                         "--json", (d / "soil.json").string()}) == 0);
  const auto s = granum::io::read_json(d / "soil.json");
  CHECK(s["reachable"] == false);
  CHECK(s["responses"][0]["model_max"].get<double>() == Approx(55.99).margin(0.005));
  CHECK(s["responses"][0]["message"].get<std::string>().find("NOT reachable") != std::string::npos);
  CHECK(s["best"]["predicted"].get<double>() == Approx(55.99).margin(0.005));
  CHECK_THAT(cap.out.str(), Catch::Contains("NOT reachable"));
  CHECK(s["solutions"].size() == 1);  // the closest achievable point only, not an iso-line

  // Multi-response needs fits over the same factors: A,B and D,E are refused.
  CHECK(cmd_study({"optimize", (d / "t7.json").string() + "," + (d / "t8.json").string(), "--target",
                       "36.17,46.30"}) == 2);
  // Two responses over A, B (replicate 1 and replicate 4 columns as stand-ins for two measurements): the
  // geometric-mean desirability is maximised where both targets are met.
  REQUIRE(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                         "rep1_deg", "--json", (d / "r1.json").string()}) == 0);
  REQUIRE(cmd_study({"optimize", (d / "t7.json").string() + "," + (d / "r1.json").string(), "--target",
                         "36.17,37.0", "--range", "A=0:0.6,B=0:0.6", "--json", (d / "multi.json").string()}) == 0);
  const auto mj = granum::io::read_json(d / "multi.json");
  CHECK(mj["best"]["desirability"].get<double>() > 0.99);
  CHECK(mj["best"]["predicted"]["rep1_deg"].get<double>() == Approx(37.0).margin(0.05));
}

TEST_CASE("study anova: Table 2 by tilt angle", "[cli][paper]") {
  Capture cap;
  const fs::path d = study_cli_temp_dir();
  REQUIRE(cmd_study({"anova", kPaper + "table1_measured_aor.csv", "--group", "material", "--response", "aor_deg",
                         "--by", "tilt_angle_deg", "--json", (d / "t2.json").string()}) == 0);
  const auto j = granum::io::read_json(d / "t2.json");
  REQUIRE(j["analyses"].size() == 2);
  CHECK(j["analyses"][0]["by_value"] == "90");
  CHECK(j["analyses"][0]["f"].get<double>() == Approx(4.76).margin(0.005));
  CHECK(j["analyses"][1]["f"].get<double>() == Approx(56.92).margin(0.005));
}

TEST_CASE("study CLI: bad input returns 2", "[cli]") {
  Capture cap;
  const fs::path d = study_cli_temp_dir();
  {
    std::ofstream f(d / "bad.csv");
    f << "A,B,y\n0.1,0.2,3\n0.2,x,4\n";
  }
  CHECK(cmd_study({}) == 2);
  CHECK(cmd_study({"frobnicate", "x.csv"}) == 2);
  CHECK(cmd_study({"fit", (d / "bad.csv").string(), "--factors", "A,B", "--response", "y"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("bad.csv:3:5: error: 'x' in column 'B' is not a number"));
  CHECK(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,Q", "--response", "average_deg"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("table7_ccd_particle_particle.csv:1:1: error: missing column 'Q'"));
  CHECK(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B"}) == 2);
  CHECK(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                       "average_deg", "--model", "A Z"}) == 2);
  CHECK(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B", "--response",
                       "average_deg", "--bogus", "1"}) == 2);
  CHECK(cmd_study({"optimize", (d / "missing.json").string(), "--target", "3"}) == 2);
  CHECK(cmd_study({"anova", kPaper + "table1_measured_aor.csv", "--group", "material"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("usage:"));
  // a factor named twice
  CHECK(cmd_study({"fit", kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,A", "--response",
                       "average_deg"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("'A' is given twice"));
  // a constant response: nothing to fit (its lack-of-fit test would read rounding noise)
  {
    std::ofstream f(d / "const.csv");
    f << "A,B,y\n0,0,5\n1,0,5\n0,1,5.000000000000001\n1,1,5\n0.5,0.5,5\n0.5,0.5,5\n";
  }
  CHECK(cmd_study({"fit", (d / "const.csv").string(), "--factors", "A,B", "--response", "y", "--model", "linear"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("the response is constant"));
  // a CSV given where a fit's JSON belongs
  CHECK(cmd_study({"optimize", (d / "const.csv").string(), "--target", "3"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("const.csv:1:1: error: not valid JSON"));
}

TEST_CASE("study fit --average: a long table with one row per replicate", "[cli][paper]") {
  Capture cap;
  const fs::path d = study_cli_temp_dir();
  // Rewrite Table 7 as 52 rows (A, B, aor); averaging the rows of each design point gives the Table 9 fit.
  const std::string src = kPaper + "table7_ccd_particle_particle.csv";
  REQUIRE(cmd_study({"fit", src, "--factors", "A,B", "--response", "rep1_deg,rep2_deg,rep3_deg,rep4_deg",
                         "--replicates", "all", "--json", (d / "all.json").string()}) == 0);
  const auto all = granum::io::read_json(d / "all.json");
  {
    std::ofstream f(d / "long.csv");
    f << "run,A,B,aor\n";
    int i = 0;  // --replicates all stacks the 4 replicate values of each run consecutively
    for (const auto& r : all["diagnostics"])
      f << (i++ / 4 + 1) << "," << r["A"].get<double>() << "," << r["B"].get<double>() << "," << r["actual"].get<double>() << "\n";
  }
  REQUIRE(cmd_study({"fit", (d / "long.csv").string(), "--factors", "A,B", "--response", "aor", "--average-by",
                         "run", "--json", (d / "avg.json").string()}) == 0);
  const auto j = granum::io::read_json(d / "avg.json");
  CHECK(j["n"] == 13);
  CHECK(anova(j, "Lack of Fit", "f") == Approx(63.25).margin(0.005));
  CHECK(j["coefficients_coded"]["AB"].get<double>() == Approx(1.3781).margin(5e-5));
  // --average collapses the 5 centre runs into one point: 9 points, no pure error, no lack-of-fit test.
  REQUIRE(cmd_study({"fit", (d / "long.csv").string(), "--factors", "A,B", "--response", "aor", "--average",
                         "--json", (d / "pts.json").string()}) == 0);
  const auto k = granum::io::read_json(d / "pts.json");
  CHECK(k["n"] == 9);
  CHECK(k["warnings"].dump().find("no pure error") != std::string::npos);
}
