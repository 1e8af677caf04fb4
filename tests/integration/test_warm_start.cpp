// Warm starts from a saved bed (granum run --bed / [start] bed), the bed's checks, and duration = "auto" (the run
// ends after the AOR observer's last sample), through the granum executable on a small drum (50 x 12 mm, 150 seeds,
// wheat softened to 1e5 Pa: NOT the paper's drum; it checks the mechanics, not the paper's numbers).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "reduced_size.hpp"

namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_warm_start_cases {
namespace {

fs::path temp_dir(const std::string& name) { return granum::test::fresh_temp_dir("granum_test_warm_" + name); }
std::string slurp(const fs::path& p) { return granum::test::slurp_file(p); }
int run_cli(const std::string& args, const fs::path& log) { return granum::test::run_granum_cli(args, log); }

nlohmann::json results(const fs::path& run) { return nlohmann::json::parse(slurp(run / "results.json")); }


// The drum's size in these tests. Under the sanitizers (GRANUM_TEST_REDUCED=1) 60 seeds and shorter runs walk the
// same code; the assertions on what the bed measures are made at full size.
struct DrumSize {
  int bodies;
  double bed_s, run_s;  // simulated time of the bed run and of each warm run
};
DrumSize drum_size() { return granum::test::reduced_size() ? DrumSize{60, 0.4, 0.35} : DrumSize{150, 1.2, 1.2}; }

// The test drum's scenario (drum.toml), in a folder of its own for this test process.
const fs::path& drum_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_dir("bed");
    const fs::path drum = fs::path(GRANUM_TEST_DATA_DIR) / "scenarios" / "warm_drum.toml";
    if (granum::test::reduced_size())
      std::ofstream(d / "drum.toml") << "extends = \"" << drum.string() << "\"\n[simulation]\nduration = "
                                     << drum_size().run_s << "\nthreads = 1\n[inserters.fill]\ncount = "
                                     << drum_size().bodies << "\n[observers.aor]\nstart = 0.1\ninterval = 0.1\n";
    else
      fs::copy_file(drum, d / "drum.toml");
    return d;
  }();
  return dir;
}

// The bed, poured once per test process in drum_dir()/run: the seeds poured and turned with wheat-wheat friction
// 0.15.
const fs::path& bed_run() {
  static const fs::path dir = [] {
    const fs::path& d = drum_dir();
    const int rc = run_cli("run \"" + (d / "drum.toml").string() + "\" --output \"" + (d / "run").string() +
                              "\" --set start.save_bed=true --set simulation.duration=" + std::to_string(drum_size().bed_s),
                          d / "log.txt");
    INFO(slurp(d / "log.txt"));
    REQUIRE(rc == 0);
    REQUIRE(fs::exists(d / "run" / "bed.gck"));
    return d;
  }();
  return dir;
}

}  // namespace

TEST_CASE("a warm start takes the bed's bodies and the scenario's own friction", "[warm]") {
  const fs::path& b = bed_run();
  const fs::path d = temp_dir("friction");
  const bool reduced = granum::test::reduced_size();
  // From the same bed, wheat-wheat friction 0.05 and 0.6: the bed forgets the 0.15 it was made with.
  double aor[2] = {0, 0};
  const double mu[2] = {0.05, 0.6};
  for (int k = 0; k < (reduced ? 1 : 2); ++k) {
    const fs::path out = d / ("run_" + std::to_string(k));
    const int rc = run_cli("run \"" + (b / "drum.toml").string() + "\" --bed \"" + (b / "run" / "bed.gck").string() +
                              "\" --output \"" + out.string() + "\" --set start.settle=0.4 --set 'interactions.\"wheat-wheat\".static_friction=" +
                              std::to_string(mu[k]) + "'",
                          d / "log.txt");
    const std::string log = slurp(d / "log.txt");
    INFO(log);
    REQUIRE(rc == 0);
    const auto j = results(out);
    CHECK(j["bodies"].get<int>() == drum_size().bodies);  // the bed's bodies, none poured in addition
    CHECK(j["warm_start"]["bed"].get<std::string>().find("bed.gck") != std::string::npos);
    CHECK(j["warm_start"]["settle_s"].get<double>() == Approx(0.4));
    CHECK(log.find("warm start from") != std::string::npos);
    CHECK(log.find("pouring") == std::string::npos);   // the inserter did not run
    // the run started where the bed ended (its clock, so the drum's angle, goes on), plus the settling
    const double bed_time = j["warm_start"]["bed_time_s"].get<double>();
    CHECK(bed_time == Approx(drum_size().bed_s).margin(1e-3));
    CHECK(j["simulated_time_s"].get<double>() == Approx(bed_time + 0.4 + drum_size().run_s).margin(1e-3));
    aor[k] = j["results"]["aor.aor_mean_deg"].get<double>();
  }
  INFO("AOR from the bed: mu 0.05 -> " << aor[0] << " deg, mu 0.6 -> " << aor[1] << " deg");
  if (!reduced) CHECK(aor[1] > aor[0] + 4.0);
}

TEST_CASE("a bed from another vessel, body count or a non-bed file is refused at start.bed with exit 2", "[warm]") {
  const fs::path& b = bed_run();
  const fs::path d = temp_dir("refuse");
  const std::string bed = (b / "run" / "bed.gck").string();
  struct Case {
    std::string set, expect;
  };
  for (const Case& c : {Case{"--set walls.drum.inner_diameter=0.06", "walls.drum.inner_diameter"},
                        Case{"--set walls.drum.plate_angle_deg=45.0", "walls.drum.plate_angle_deg"},
                        Case{"--set inserters.fill.count=" + std::to_string(drum_size().bodies - 1),
                             std::to_string(drum_size().bodies) + " bodies"},
                        Case{"--set shapes.wheat.diameter_reductions=[0.3e-3,0.9e-3,1.6e-3]", "shape catalogue differs"}}) {
    const fs::path out = d / "out";
    const int rc = run_cli("run \"" + (b / "drum.toml").string() + "\" --bed \"" + bed + "\" --output \"" +
                              out.string() + "\" " + c.set,
                          d / "log.txt");
    const std::string log = slurp(d / "log.txt");
    INFO(c.set << "\n" << log);
    CHECK(rc == 2);
    if (!c.expect.empty()) CHECK(log.find(c.expect) != std::string::npos);
    CHECK(log.find("start.bed") != std::string::npos);  // located at the key it came from
    CHECK_FALSE(fs::exists(out));                      // nothing written
  }
  // the wall materials may differ: that is what a particle-material campaign varies
  {
    const fs::path out = d / "steel_to_acrylic";
    const int rc = run_cli("run \"" + (b / "drum.toml").string() + "\" --bed \"" + bed + "\" --output \"" + out.string() +
                              "\" --set walls.drum.base_material=acrylic --set simulation.duration=0.05 --set start.settle=0.01",
                          d / "log.txt");
    INFO(slurp(d / "log.txt"));
    CHECK(rc == 0);
  }
  // not a checkpoint at all
  std::ofstream(d / "junk.gck") << "GRANUMCK but not really";
  const int rc = run_cli("run \"" + (b / "drum.toml").string() + "\" --bed \"" + (d / "junk.gck").string() +
                            "\" --output \"" + (d / "junk_out").string() + "\"",
                        d / "log.txt");
  const std::string log = slurp(d / "log.txt");
  INFO(log);
  CHECK(rc == 2);
  CHECK(log.find("start.bed") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "junk_out"));
  fs::remove_all(d);
}

TEST_CASE("a warm-started run restarts from its checkpoint bit for bit", "[warm][checkpoint]") {
  const fs::path& b = bed_run();
  const fs::path d = temp_dir("restart");
  const std::string args = "run \"" + (b / "drum.toml").string() + "\" --bed \"" + (b / "run" / "bed.gck").string() +
                           "\" --set start.settle=0.2 --set simulation.duration=0.4 --set checkpoint.interval=0.15 "
                           "--set checkpoint.keep=10 --output ";
  REQUIRE(run_cli(args + "\"" + (d / "whole").string() + "\"", d / "log.txt") == 0);
  std::vector<fs::path> cks;
  for (const auto& e : fs::directory_iterator(d / "whole" / "checkpoints")) cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  REQUIRE(cks.size() >= 3);
  // one from the settling phase, one from the run
  for (const fs::path& ck : {cks.front(), cks[cks.size() - 2]}) {
    const fs::path out = d / ("from_" + ck.stem().string());
    const int rc = run_cli("run --restart \"" + ck.string() + "\" --output \"" + out.string() + "\"", d / "log2.txt");
    INFO(slurp(d / "log2.txt"));
    REQUIRE(rc == 0);
    CHECK(results(out)["state_digest"] == results(d / "whole")["state_digest"]);
  }
  fs::remove_all(d);
}

TEST_CASE("duration = auto ends the run after the last AOR sample of a steady series", "[warm][auto]") {
  const fs::path& b = bed_run();
  const fs::path d = temp_dir("auto");
  const fs::path out = d / "run";
  const int rc = run_cli("run \"" + (b / "drum.toml").string() + "\" --bed \"" + (b / "run" / "bed.gck").string() +
                            "\" --output \"" + out.string() +
                            "\" --set start.settle=0.1 --set simulation.duration='\"auto\"' --set simulation.max_duration=20"
                            " --set observers.aor.steady=true --set observers.aor.steady_window=0.3"
                            " --set observers.aor.probe_interval=0.05"
                            " --set observers.aor.steady_tolerance=3.0 --set observers.aor.start=0"
                            " --set observers.aor.interval=0.3",
                        d / "log.txt");
  const std::string log = slurp(d / "log.txt");
  INFO(log);
  REQUIRE(rc == 0);
  const auto j = results(out);
  const double steady = j["results"]["aor.steady_at_s"].get<double>();
  CHECK(steady >= 0.3 - 1e-9);  // the trend test needs one window of probes
  CHECK(j["results"]["aor.samples_taken"].get<double>() == 3);
  // it ended right after the third sample: settle + steady + 2 intervals, not the 20 s maximum
  const double run_time = j["simulated_time_s"].get<double>() - j["warm_start"]["bed_time_s"].get<double>() - 0.1;
  CHECK(run_time == Approx(steady + 2 * 0.3).margin(0.011));
  CHECK(log.find("the run ends here") != std::string::npos);
  // a duration that gives no steps, or is not a number, is refused at its key
  for (const std::string bad : {"inf", "1e300", "-1.0", "'\"soon\"'"}) {
    const int r2 = run_cli("check \"" + (b / "drum.toml").string() + "\" --set simulation.duration=" + bad, d / "log3.txt");
    const std::string l3 = slurp(d / "log3.txt");
    INFO(bad << ": " << l3);
    CHECK(r2 == 2);
    CHECK(l3.find("simulation.duration") != std::string::npos);
  }
  fs::remove_all(d);
}

TEST_CASE("a campaign with [bed] warm_start pours one bed and starts every point from it", "[warm][campaign]") {
  const fs::path& b = drum_dir();  // the campaign pours its own bed
  const fs::path d = temp_dir("campaign");
  std::ofstream(d / "study.toml") << "scenario = \"" << (b / "drum.toml").string() << R"("
replicates = 2
jobs = 2
set = ["start.settle=0.2"]
[bed]
warm_start = true
duration = 0.3
[design]
type = "full_factorial"
levels = 3
[[factors]]
name = "A"
key = 'interactions."wheat-wheat".static_friction'
low = 0.1
high = 0.5
[[responses]]
name = "aor"
result = "aor.aor_mean_deg"
[analysis]
model = "quadratic"
)";
  const std::string cmd = "study run \"" + (d / "study.toml").string() + "\" --output \"" + (d / "c").string() +
                          "\" --threads 1";
  const int rc = run_cli(cmd, d / "log.txt");
  INFO(slurp(d / "log.txt"));
  REQUIRE(rc == 0);
  const fs::path bed = d / "c" / "points" / "bed" / "bed.gck";
  REQUIRE(fs::exists(bed));
  const auto bed_time = fs::last_write_time(bed);
  // every point started from the campaign's bed; the two replicates of a point differ (their seeds draw the
  // start.perturb velocities), so the design's pure error is not zero
  std::vector<std::string> digests;
  for (const auto& e : fs::directory_iterator(d / "c" / "points")) {
    if (!e.is_directory() || e.path().filename() == "bed") continue;
    const auto j = results(e.path());
    CHECK(fs::equivalent(j["warm_start"]["bed"].get<std::string>(), bed));
    CHECK(j["bodies"].get<int>() == drum_size().bodies);
    digests.push_back(j["state_digest"].get<std::string>());
  }
  CHECK(digests.size() == 6);
  std::sort(digests.begin(), digests.end());
  CHECK(std::unique(digests.begin(), digests.end()) == digests.end());
  // resumed: nothing poured or run again
  const int rc2 = run_cli(cmd + " --resume", d / "log2.txt");
  INFO(slurp(d / "log2.txt"));
  CHECK(rc2 == 0);
  CHECK(fs::last_write_time(bed) == bed_time);
  // resumed with another setting: refused (exit 2), nothing run
  const int rc3 = run_cli(cmd + " --resume --set 'interactions.\"wheat-steel\".static_friction=0.6'", d / "log3.txt");
  INFO(slurp(d / "log3.txt"));
  CHECK(rc3 == 2);
  CHECK(slurp(d / "log3.txt").find("another study file, base scenario or --set list") != std::string::npos);
  fs::remove_all(d);
}

}  // namespace test_warm_start_cases
