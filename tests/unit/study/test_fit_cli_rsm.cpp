// `granum study fit` extras through the CLI: fit summary, canonical analysis, --predict and the
// pseudo-replication warning in the text and JSON output; bad --predict input exits with 2.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "granum/io/json_file.hpp"
#include "commands.hpp"
#include "cli_test_helpers.hpp"
#include "paper_data_dir.hpp"
#include "rsm_test_helpers.hpp"

using granum::cli::cmd_study;
namespace fs = std::filesystem;

namespace {
fs::path rsm_cli_dir() { return granum::test::cli_temp_dir("granum_rsm_cli_test_"); }

// A wide table of the 13-run CCD (A, B at 0.15/0.45) with 4 replicate columns per run.
void write_replicate_table(const fs::path& p, double run_sd, double sub_sd, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::MatrixXd c = granum::test::rsm_ccd13();
  std::ofstream f(p);
  f << "A,B,r1,r2,r3,r4\n";
  for (long r = 0; r < c.rows(); ++r) {
    const double run = 40 + 10 * c(r, 0) + 5 * c(r, 1) - 2 * c(r, 0) * c(r, 0) + run_sd * granum::test::rsm_normal(rng);
    f << 0.3 + 0.15 * c(r, 0) << "," << 0.3 + 0.15 * c(r, 1);
    for (int j = 0; j < 4; ++j) f << "," << run + sub_sd * granum::test::rsm_normal(rng);
    f << "\n";
  }
}
}  // namespace

TEST_CASE("study fit prints and writes the fit summary, canonical analysis and predictions", "[cli][fit]") {
  granum::test::Capture cap;
  const fs::path d = rsm_cli_dir();
  const std::string out = (d / "t7.json").string();
  REQUIRE(cmd_study({"fit", granum::test::kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B",
                         "--response", "rep1_deg,rep2_deg,rep3_deg,rep4_deg", "--predict", "A=0.3,B=0.2",
                         "--predict", "B=0.36,A=0.15", "--confirm-runs", "3", "--json", out}) == 0);
  const auto j = granum::io::read_json(out);
  REQUIRE(j.contains("fit_summary"));
  REQUIRE(j["fit_summary"]["orders"].size() == 4);
  CHECK(j["fit_summary"]["orders"][3]["order"] == "Cubic");
  CHECK(j["fit_summary"]["orders"][3]["aliased"] == true);  // the 13-run CCD cannot fit A3, B3
  // The quadratic row of the summary is the fit itself: same R² and lack-of-fit F as the main output.
  CHECK(j["fit_summary"]["orders"][2]["r2"].get<double>() == Approx(j["r2"].get<double>()).epsilon(1e-12));
  REQUIRE(j.contains("canonical"));
  CHECK(j["canonical"]["available"] == true);
  CHECK(j["canonical"]["eigenvalues"].size() == 2);
  REQUIRE(j["predictions"].size() == 2);
  // The mean prediction from the written coded coefficients (coding centre 0.3, half-range 0.15).
  const auto& cc = j["coefficients_coded"];
  const double a = 0.0, b = (0.2 - 0.3) / 0.15;
  const double yhat = cc["Intercept"].get<double>() + cc["A"].get<double>() * a + cc["B"].get<double>() * b +
                      cc["AB"].get<double>() * a * b + cc["A2"].get<double>() * a * a + cc["B2"].get<double>() * b * b;
  const auto& p0 = j["predictions"][0];
  CHECK(p0["predicted"].get<double>() == Approx(yhat).epsilon(1e-10));
  CHECK(p0["confirm_runs"] == 3);
  CHECK(p0["point"]["B"].get<double>() == Approx(0.2));
  CHECK(j["predictions"][1]["point"]["A"].get<double>() == Approx(0.15));
  const double lo = p0["ci95"][0].get<double>(), hi = p0["ci95"][1].get<double>();
  CHECK(lo < yhat);
  CHECK(hi > yhat);
  CHECK(p0["pi95"][0].get<double>() < lo);
  CHECK(j.contains("pseudo_replication"));  // 4 replicate columns: checked, but row means are fitted: no warning
  CHECK(cap.err.str().find("pseudo-replication") == std::string::npos);
  CHECK_THAT(cap.out.str(), Catch::Contains("Fit summary"));
  CHECK_THAT(cap.out.str(), Catch::Contains("Suggested:"));
  CHECK_THAT(cap.out.str(), Catch::Contains("Canonical analysis"));
  CHECK_THAT(cap.out.str(), Catch::Contains("PI of one new run"));

  // A linear model: no canonical analysis, and the JSON says why.
  REQUIRE(cmd_study({"fit", granum::test::kPaper + "table7_ccd_particle_particle.csv", "--factors", "A,B",
                         "--response", "average_deg", "--model", "linear", "--json", (d / "lin.json").string()}) == 0);
  const auto jl = granum::io::read_json(d / "lin.json");
  CHECK(jl["canonical"]["available"] == false);
  CHECK_THAT(jl["canonical"]["reason"].get<std::string>(), Catch::Contains("not a full quadratic"));
  CHECK_FALSE(jl.contains("predictions"));
}

TEST_CASE("study fit warns when replicate columns are sub-samples of one run", "[cli][fit]") {
  granum::test::Capture cap;
  const fs::path d = rsm_cli_dir();
  write_replicate_table(d / "pseudo.csv", 0.5, 0.05, 3);
  REQUIRE(cmd_study({"fit", (d / "pseudo.csv").string(), "--factors", "A,B", "--response", "r1,r2,r3,r4",
                         "--replicates", "all", "--json", (d / "p.json").string()}) == 0);
  const auto j = granum::io::read_json(d / "p.json");
  REQUIRE(j.contains("pseudo_replication"));
  CHECK(j["pseudo_replication"]["detected"] == true);
  CHECK(j["pseudo_replication"]["df"][0] == 4);
  CHECK(j["pseudo_replication"]["df"][1] == 39);
  CHECK(j["pseudo_replication"]["p_value"].get<double>() < 0.01);
  CHECK_THAT(j["pseudo_replication"]["message"].get<std::string>(), Catch::Contains("--replicates mean"));
  CHECK_THAT(cap.err.str(), Catch::Contains("warning: pseudo-replication"));
  CHECK_THAT(j["warnings"].dump(), Catch::Contains("pseudo-replication"));

  // The same values as a long table with a run id: --average-by fits run means, so the check is reported, not warned.
  {
    std::ifstream in(d / "pseudo.csv");
    std::ofstream f(d / "long.csv");
    std::string line;
    std::getline(in, line);
    f << "run,A,B,y\n";
    for (int run = 1; std::getline(in, line); ++run) {
      std::vector<std::string> v;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) v.push_back(cell);
      for (int k = 2; k < 6; ++k) f << run << "," << v[0] << "," << v[1] << "," << v[static_cast<std::size_t>(k)] << "\n";
    }
  }
  cap.err.str("");
  REQUIRE(cmd_study({"fit", (d / "long.csv").string(), "--factors", "A,B", "--response", "y", "--average-by", "run",
                         "--json", (d / "l.json").string()}) == 0);
  const auto jl = granum::io::read_json(d / "l.json");
  CHECK(jl["n"] == 13);
  CHECK(jl["pseudo_replication"]["detected"] == true);
  CHECK(jl["pseudo_replication"]["f"].get<double>() == Approx(j["pseudo_replication"]["f"].get<double>()).epsilon(1e-6));
  CHECK_THAT(jl["pseudo_replication"]["message"].get<std::string>(), Catch::Contains("as it should"));
  CHECK(cap.err.str().find("pseudo-replication") == std::string::npos);

  // Independent replicates (no run effect): no warning.
  write_replicate_table(d / "indep.csv", 0.0, 0.5, 5);
  cap.err.str("");
  REQUIRE(cmd_study({"fit", (d / "indep.csv").string(), "--factors", "A,B", "--response", "r1,r2,r3,r4",
                         "--replicates", "all", "--json", (d / "i.json").string()}) == 0);
  const auto ji = granum::io::read_json(d / "i.json");
  CHECK(ji["pseudo_replication"]["p_value"].get<double>() >= 0.01);
  CHECK(ji["pseudo_replication"]["detected"] == false);
  CHECK(cap.err.str().find("pseudo-replication") == std::string::npos);
}

TEST_CASE("study fit --predict: bad points exit with 2", "[cli][fit]") {
  granum::test::Capture cap;
  const std::string src = granum::test::kPaper + "table7_ccd_particle_particle.csv";
  auto fit_with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a{"fit", src, "--factors", "A,B", "--response", "average_deg"};
    a.insert(a.end(), extra.begin(), extra.end());
    return cmd_study(a);
  };
  CHECK(fit_with({"--predict", "A=0.3,Q=0.2"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("--predict: 'Q' is not one of the factors"));
  CHECK(fit_with({"--predict", "A=0.3"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("needs a value for factor B"));
  CHECK(fit_with({"--predict", "A=0.3,B=high"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("'high' is not a number"));
  CHECK(fit_with({"--predict", "A0.3,B=0.2"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("is not NAME=VALUE"));
  CHECK(fit_with({"--predict", "A=0.3,B=0.2", "--confirm-runs", "0"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("--confirm-runs must be a whole number"));
  CHECK(fit_with({"--predict"}) == 2);
  CHECK_THAT(cap.err.str(), Catch::Contains("usage:"));
  CHECK(fit_with({"--predict", "A=0.3,B=0.2"}) == 0);
}
