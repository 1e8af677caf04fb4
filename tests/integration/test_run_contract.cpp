// The run contract of `granum run` (README): a run that cannot mean anything fails, bad input is refused before
// anything is written, a rerun with --force replaces its folder, and results.json says what made it.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"

namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_run_contract_cases {
namespace {

fs::path temp_dir(const std::string& name) { return granum::test::fresh_temp_dir("granum_test_contract_" + name); }
std::string slurp(const fs::path& p) { return granum::test::slurp_file(p); }
int run_cli(const std::string& args, const fs::path& log) { return granum::test::run_granum_cli(args, log); }

const std::string kDemo = std::string(GRANUM_SOURCE_DIR) + "/examples/wheat_drum/demo.toml";
// These tests check what a run reports, not what it measures: 60 seeds instead of the demo's 250 keep them quick,
// under the sanitizers too.
const std::string kFew = " --set inserters.fill.count=60";

}  // namespace

TEST_CASE("a run that ends while its pour goes on fails with exit 3, and its AOR samples are not valid", "[contract]") {
  const fs::path d = temp_dir("pour");
  // 60 seeds at 50 per second: the pour would take 1.2 s, the run is 0.6 s
  const int rc = run_cli("run \"" + kDemo + "\" --output \"" + (d / "run").string() + "\"" + kFew +
                             " --set inserters.fill.rate=50.0 --set simulation.duration=0.6 --set observers.aor.start=0.2"
                             " --set observers.aor.interval=0.1 --threads 1",
                         d / "log.txt");
  const std::string log = slurp(d / "log.txt");
  INFO(log);
  CHECK(rc == 3);
  CHECK(log.find("while still pouring") != std::string::npos);
  const auto j = nlohmann::json::parse(slurp(d / "run" / "results.json"));
  CHECK(j["results"]["aor.samples"].get<double>() == 0);  // every sample was taken on a bed still being poured
  CHECK(slurp(d / "run" / "aor.csv").find("still being poured") != std::string::npos);
  CHECK_FALSE(j["failures"].empty());
  fs::remove_all(d);
}

TEST_CASE("a rerun with --force replaces its run folder as a whole and refuses any other folder", "[contract]") {
  const fs::path d = temp_dir("force");
  const fs::path out = d / "run";
  const std::string base = "run \"" + kDemo + "\" --output \"" + out.string() + "\" --threads 1" + kFew +
                           " --set simulation.duration=0.3"
                           " --set observers.aor.start=0.1 --set observers.aor.interval=0.05";
  REQUIRE(run_cli(base, d / "log1.txt") == 0);
  REQUIRE(fs::exists(out / "aor_sample_4.svg"));
  // the rerun takes two samples: the old third and fourth pictures must not stay beside them
  REQUIRE(run_cli(base + " --set observers.aor.samples=2 --force", d / "log2.txt") == 0);
  CHECK(fs::exists(out / "aor_sample_2.svg"));
  CHECK_FALSE(fs::exists(out / "aor_sample_3.svg"));
  CHECK_FALSE(fs::exists(out / "aor_sample_4.svg"));
  // a folder that is no run folder is never emptied
  const fs::path other = d / "notes";
  fs::create_directories(other);
  std::ofstream(other / "thesis.tex") << "precious";
  const int rc = run_cli("run \"" + kDemo + "\" --output \"" + other.string() + "\" --force", d / "log3.txt");
  INFO(slurp(d / "log3.txt"));
  CHECK(rc == 2);
  CHECK(fs::exists(other / "thesis.tex"));
  // bad input with --force leaves the old run as it was
  const int rc4 = run_cli(base + " --force --set simulation.duration=-1", d / "log4.txt");
  CHECK(rc4 == 2);
  CHECK(fs::exists(out / "aor_sample_2.svg"));
  fs::remove_all(d);
}

TEST_CASE("results.json names what made it, and bad thread counts and log levels are refused", "[contract]") {
  const fs::path d = temp_dir("prov");
  REQUIRE(run_cli("run \"" + kDemo + "\" --output \"" + (d / "run").string() + "\" --threads 2" + kFew +
                  " --set simulation.duration=0.2"
                  " --set observers.aor.start=0.15",
                  d / "log.txt") == 0);
  const auto j = nlohmann::json::parse(slurp(d / "run" / "results.json"));
  const auto& p = j["provenance"];
  CHECK(p["granum_version"].get<std::string>().size() > 0);
  CHECK(p["git_commit"].get<std::string>().size() > 0);
  CHECK(p["threads"].get<int>() == 2);
  CHECK(p["seed"].get<long long>() == 20240501);
  CHECK(p["command_line"].get<std::string>().find("--threads 2") != std::string::npos);
  CHECK(p["resolved_scenario_fnv1a"].get<std::string>().size() == 16);
  CHECK(p.contains("engine_build"));
  CHECK(slurp(d / "run" / "granum.log").find("AOR =") != std::string::npos);
  for (const std::string bad : {"--threads 99999", "--threads -1", "--set simulation.threads=5000"}) {
    const int rc = run_cli("check \"" + kDemo + "\" " + bad, d / "bad.txt");
    INFO(bad << ": " << slurp(d / "bad.txt"));
    CHECK(rc == 2);
  }
  const int rc = run_cli("--log-level loud check \"" + kDemo + "\"", d / "bad.txt");
  CHECK(rc == 2);
  CHECK(slurp(d / "bad.txt").find("--log-level") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("a run that blows up after its last periodic health check still fails with exit 3", "[contract]") {
  const fs::path d = temp_dir("health");
  // seeds poured at 1e4 m/s leave the drum in their first step; 0.01 s = 144 steps, so no periodic check
  // (every 1000 steps) sees it: only the check at the end of the run does
  const int rc = run_cli("run \"" + kDemo + "\" --output \"" + (d / "run").string() +
                             "\" --set simulation.duration=0.01 --set inserters.fill.initial_speed=1e4 --set inserters.fill.count=5"
                             " --set inserters.fill.rate=1e5 --threads 1",
                         d / "log.txt");
  const std::string log = slurp(d / "log.txt");
  INFO(log);
  CHECK(rc == 3);
  CHECK(log.find("simulation failed: step 144") != std::string::npos);  // the check at the end of the run
  CHECK_FALSE(fs::exists(d / "run" / "results.json"));                 // nothing reported on the wreck
  fs::remove_all(d);
}

TEST_CASE("a scenario that extends, or an STL wall that reads, a folder or a device is refused with exit 2", "[contract]") {
  const fs::path d = temp_dir("nonregular");
  for (const std::string target : {"/dev/zero", "."}) {
    std::ofstream(d / "s.toml") << "extends = \"" << target << "\"\n";
    const int rc = run_cli("check \"" + (d / "s.toml").string() + "\"", d / "log.txt");
    const std::string log = slurp(d / "log.txt");
    INFO(target << ": " << log);
    CHECK(rc == 2);
    CHECK(log.find("s.toml:1:") != std::string::npos);
    CHECK(log.find("not a regular file") != std::string::npos);
  }
  std::ofstream(d / "w.toml") << "extends = \"" << std::string(GRANUM_SOURCE_DIR)
                              << "/examples/wheat_drum/demo.toml\"\n[walls.mesh]\ntype = \"stl\"\nfile = \"/dev/zero\"\n"
                                 "material = \"steel\"\n";
  const int rc = run_cli("check \"" + (d / "w.toml").string() + "\"", d / "log.txt");
  const std::string log = slurp(d / "log.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK(log.find("not a regular file") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("bodies that cannot fit in memory or in the drum are refused at their count with exit 2 and no run folder",
          "[contract]") {
  const fs::path d = temp_dir("fit");
  const std::string run = "run \"" + kDemo + "\" --threads 1 --output \"" + (d / "run").string() + "\" ";
  // 1e9 seven-sphere seeds: refused from the memory estimate, before anything is allocated (was std::bad_alloc)
  int rc = run_cli(run + "--set inserters.fill.count=1000000000", d / "log1.txt");
  std::string log = slurp(d / "log1.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK(log.find("cli:--set inserters.fill.count=1000000000: error: inserters.fill.count:") != std::string::npos);
  CHECK(log.find("GB of memory") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "run"));
  // 2000 seeds are about three times what the 60 x 16 mm drum holds even at random close packing
  rc = run_cli(run + "--set inserters.fill.count=2000", d / "log2.txt");
  log = slurp(d / "log2.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK(log.find("more than the drum holds") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "run"));  // found while inserting: the folder this run made is gone again
  // a drum narrower than a seed is long
  rc = run_cli(run + "--set walls.drum.inner_diameter=0.005", d / "log3.txt");
  log = slurp(d / "log3.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK(log.find("cannot fit the drum") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "run"));
  fs::remove_all(d);
}

TEST_CASE("a time step over the stability limit is refused with exit 2 before a run folder exists, and a runtime "
          "failure is reported once",
          "[contract]") {
  const fs::path d = temp_dir("late");
  int rc = run_cli("run \"" + kDemo + "\" --threads 1 --output \"" + (d / "run").string() + "\" --set simulation.dt=1e-3",
                   d / "log1.txt");
  std::string log = slurp(d / "log1.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK_FALSE(fs::exists(d / "run"));
  // found by the engine, placed where the user wrote it (was "<input>: error: time_step")
  CHECK(log.find("cli:--set simulation.dt=1e-3: error: simulation.dt: time step") != std::string::npos);
  // the instability of the health-check test: its message once on the terminal (and once in granum.log)
  rc = run_cli("run \"" + kDemo + "\" --output \"" + (d / "run2").string() +
                   "\" --set simulation.duration=0.01 --set inserters.fill.initial_speed=1e4 --set inserters.fill.count=5"
                   " --set inserters.fill.rate=1e5 --threads 1",
               d / "log2.txt");
  log = slurp(d / "log2.txt");
  INFO(log);
  CHECK(rc == 3);
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  };
  CHECK(count(log, "simulation failed") == 1);
  CHECK(count(slurp(d / "run2" / "granum.log"), "simulation failed") == 1);
  fs::remove_all(d);
}

TEST_CASE("log level debug says where each plugin came from, and info does not", "[contract]") {
  const fs::path d = temp_dir("debug");
  REQUIRE(run_cli("--log-level debug check \"" + kDemo + "\"", d / "debug.txt") == 0);
  REQUIRE(run_cli("check \"" + kDemo + "\"", d / "info.txt") == 0);
  const std::string debug = slurp(d / "debug.txt"), info = slurp(d / "info.txt");
  INFO(debug);
  CHECK(debug.find("walls.drum: drum from ") != std::string::npos);
  CHECK(debug.find("observers.aor: aor from ") != std::string::npos);
  CHECK(info.find(" from ") == std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("a run of no steps and an infinite parameter are refused at their key with exit 2", "[contract]") {
  const fs::path d = temp_dir("nosteps");
  struct Case {
    std::string set, key, text;
  };
  for (const Case& c : {Case{"materials.wheat.density=1e300", "simulation.duration", "shorter than one time step"},
                        Case{"simulation.duration=1e-300", "simulation.duration", "shorter than one time step"},
                        Case{"walls.drum.rpm=inf", "walls.drum.rpm", "not finite"},
                        Case{"walls.drum.rpm=-inf", "walls.drum.rpm", "not finite"}}) {
    const int rc = run_cli("run \"" + kDemo + "\" --output \"" + (d / "run").string() + "\" --set " + c.set, d / "log.txt");
    const std::string log = slurp(d / "log.txt");
    INFO(c.set << "\n" << log);
    CHECK(rc == 2);
    CHECK(log.find(c.key + ": ") != std::string::npos);
    CHECK(log.find(c.text) != std::string::npos);
    CHECK_FALSE(fs::exists(d / "run"));
  }
  fs::remove_all(d);
}

}  // namespace test_run_contract_cases
