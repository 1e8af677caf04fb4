// `granum study posterior` and `granum study joint` called in-process: JSON contract, verdicts, bad input -> 2.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "granum/io/json_file.hpp"
#include "commands.hpp"
#include "../study/cli_test_helpers.hpp"
#include "reduced_size.hpp"
#include "paper_data_dir.hpp"
#include "temp_dir.hpp"

using granum::cli::cmd_study;
namespace fs = std::filesystem;

namespace {
using granum::test::kPaper;
const std::string kExample = std::string(GRANUM_SOURCE_DIR) + "/examples/paper/";
fs::path temp_dir() { return granum::test::cli_temp_dir("granum_posterior_cli_test_"); }
using granum::test::Capture;
}  // namespace

TEST_CASE("study posterior: the paper's 90° calibration through the CLI", "[cli][posterior][paper]") {
  Capture cap;
  const fs::path d = temp_dir();
  const std::string out = (d / "post.json").string();
  REQUIRE(cmd_study({"posterior", kExample + "out/table9_fit.json", "--data", kPaper + "table1_measured_aor.csv",
                         "--response", "aor_deg", "--where", "tilt_angle_deg=90", "--range", "A=0:0.6,B=0:0.6",
                         "--iterations", "40000", "--seed", "3", "--json", out, "--svg", (d / "post.svg").string(),
                         "--samples", (d / "s.csv").string(), "--thin", "10"}) == 0);
  const auto j = granum::io::read_json(out);
  CHECK(j["data"]["n"] == 20);
  CHECK(j["data"]["mean"].get<double>() == Approx(36.178).margin(5e-4));
  const auto& ps = j["posterior"]["parameters"];
  REQUIRE(ps.size() == 2);
  CHECK(ps[0]["name"] == "A");
  CHECK(ps[1]["sd_ratio"].get<double>() > 0.85);
  CHECK(j["identifiability"]["parameters"][0]["verdict"] == "identified");
  CHECK(j["identifiability"]["parameters"][1]["verdict"] == "flat: not identified");
  CHECK(j["solution_set"]["ranges"]["A"][0].get<double>() == Approx(0.150).margin(0.005));
  CHECK(j["posterior"]["hdr"]["exact"] == true);
  CHECK(j["posterior"]["hdr"]["inside"].size() == 121);
  CHECK(fs::file_size(d / "post.svg") > 1000);
  CHECK(cap.out.str().find("flat: not identified") != std::string::npos);
  // 4 chains x 20000 kept draws / 10.
  std::ifstream s(d / "s.csv");
  std::string line;
  int lines = 0;
  while (std::getline(s, line)) ++lines;
  CHECK(lines == 1 + 4 * 2000);
}

TEST_CASE("study joint: eight drums, shared A and B, per-material D and E", "[cli][posterior][joint][paper]") {
  Capture cap;
  const fs::path d = temp_dir();
  const std::string out = (d / "joint.json").string();
  // Reduced size (sanitizer pass): a short chain walks the same code; the Monte Carlo assertions need the full one.
  const bool reduced = granum::test::reduced_size();
  REQUIRE(cmd_study({"joint", kExample + "uncertainty/joint_drums.toml", "--iterations", reduced ? "4000" : "60000",
                         "--seed", "2", "--json", out}) == 0);
  const auto j = granum::io::read_json(out);
  REQUIRE(j["posterior"]["parameters"].size() == 10);
  REQUIRE(j["predictions"].size() == 8);
  REQUIRE(j.contains("sequential"));
  if (reduced) return;
  // The four 90° drums share one prediction (one surface of A, B): equal within Monte Carlo noise.
  std::map<std::string, nlohmann::json> pred;
  for (const auto& p : j["predictions"]) pred[p["condition"].get<std::string>()] = p;
  const double soil90 = pred["Soil_90"]["predicted_mean"].get<double>();
  for (const char* m : {"Steel_90", "PLA_90", "Acrylic_90"}) CHECK(pred[m]["predicted_mean"].get<double>() == Approx(soil90).margin(0.15));
  // Soil at 45° (61.3° measured) is beyond the surface's maximum (56.0°): predicted below the measurement, the
  // worst-fitting 45° drum, and D_Soil pushed to the top of its box. (Its predictive p is ~0.08, not < 0.05: the
  // soil replicates scatter by 3.8° and the surface is uncertain at the corner, so the misfit is not significant.)
  CHECK(pred["Soil_45"]["predicted_mean"].get<double>() < pred["Soil_45"]["measured_mean"].get<double>() - 2);
  for (const char* m : {"Steel_45", "PLA_45", "Acrylic_45"})
    CHECK(pred[m]["predictive_p"].get<double>() > pred["Soil_45"]["predictive_p"].get<double>());
  double d_soil = 0;
  for (const auto& p : j["posterior"]["parameters"])
    if (p["name"] == "D_Soil") d_soil = p["median"].get<double>();
  CHECK(d_soil > 0.5);
  // The sequential procedure is reported next to the joint intervals, with the published points.
  CHECK(j["sequential"]["parameters"][0]["name"] == "A");
  CHECK(j["sequential"]["parameters"][0]["sequential"].get<double>() == Approx(0.15));
}

TEST_CASE("study joint: the file is validated by its schema, every error at its key", "[cli][posterior]") {
  Capture cap;
  const granum::test::TempDir tmp("granum_joint_schema");
  const fs::path& d = tmp.path();
  const std::string fit = kExample + "out/table9_fit.json", data = kPaper + "table1_measured_aor.csv";
  // a misspelt condition key (surogate), a misspelt prior and a negative sd: each refused where it is written
  std::ofstream(d / "j.toml") << "data = \"" << data << "\"\nresponse = \"aor_deg\"\n[parameters]\n"
                              << "A = { range = [0.0, 0.6], prior = \"normall\" }\nB = { range = [0.0, 0.6], "
                              << "prior = \"normal\", mean = 0.3, sd = -1.0 }\n[surrogates]\naor90 = \"" << fit
                              << "\"\n[conditions]\nSteel_90 = { surogate = \"aor90\", where = { material = "
                              << "\"Steel\", tilt_angle_deg = 90 } }\n";
  CHECK(cmd_study({"joint", (d / "j.toml").string()}) == 2);
  const std::string err = cap.err.str();
  INFO(err);
  CHECK(err.find("j.toml:4:") != std::string::npos);
  CHECK(err.find("parameters.A.prior") != std::string::npos);
  CHECK(err.find("did you mean \"normal\"") != std::string::npos);
  // the parameter errors stop the reading: fix them and the condition's key is named next
  std::ofstream(d / "k.toml") << "data = \"" << data << "\"\nresponse = \"aor_deg\"\n[parameters]\n"
                              << "A = { range = [0.0, 0.6] }\nB = { range = [0.0, 0.6] }\n[surrogates]\naor90 = \""
                              << fit << "\"\n[conditions]\nSteel_90 = { surogate = \"aor90\" }\n";
  CHECK(cmd_study({"joint", (d / "k.toml").string()}) == 2);
  const std::string err2 = cap.err.str();
  CHECK(err2.find("k.toml:9:") != std::string::npos);
  CHECK(err2.find("conditions.Steel_90.surogate: unknown key") != std::string::npos);
  CHECK(err2.find("did you mean 'surrogate'") != std::string::npos);
  CHECK(cmd_study({"joint", d.string()}) == 2);  // a folder
  fs::remove_all(d);
}

TEST_CASE("study posterior / joint: bad input returns 2", "[cli][posterior]") {
  Capture cap;
  const std::string fit = kExample + "out/table9_fit.json", data = kPaper + "table1_measured_aor.csv";
  CHECK(cmd_study({"posterior", fit, "--data", data}) == 2);                                    // no --response
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "nope"}) == 2);              // no such column
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "aor_deg", "--where", "tilt_angle_deg=30"}) == 2);
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "aor_deg", "--range", "Q=0:1"}) == 2);
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "aor_deg", "--prior", "A=normal:0.3"}) == 2);
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "aor_deg", "--candidate", "x"}) == 2);
  CHECK(cmd_study({"posterior", fit, "--data", data, "--response", "aor_deg", "--bogus", "1"}) == 2);
  CHECK(cmd_study({"posterior", "/nonexistent.json", "--data", data, "--response", "aor_deg"}) == 2);
  CHECK(cmd_study({"joint", "/nonexistent.toml"}) == 2);
  CHECK(cap.err.str().find("at least 2 replicates") != std::string::npos);
}
