// The malformed-scenario corpus (tests/data/bad_scenarios/): every file must be refused by `granum check` with exit
// code 2, each `# expect:` fragment in the message, the location `file:LINE:` of the line marked `# <-- error`, and
// `granum run` must leave no output folder behind.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_bad_scenarios_cases {
namespace {

struct Outcome {
  int code;
  std::string err;
};

Outcome run_cli(const std::string& args) {
  // One file per call and process: ctest runs test cases of this executable in parallel.
  static int counter = 0;
  const fs::path err = fs::temp_directory_path() /
                       ("granum_bad_scenario_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(++counter) + ".txt");
  const std::string cmd = std::string(GRANUM_EXE) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  std::stringstream ss;
  {
    std::ifstream in(err);
    ss << in.rdbuf();
  }
  fs::remove(err);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

struct Case {
  fs::path file;
  std::vector<std::string> expects;
  int marker_line = 0;
};

Case read_case(const fs::path& f) {
  Case c{f, {}, 0};
  std::ifstream in(f);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string tag = "# expect: ";
    if (line.rfind(tag, 0) == 0) c.expects.push_back(line.substr(tag.size()));
    if (line.find("# <-- error") != std::string::npos && c.marker_line == 0) c.marker_line = n;
  }
  return c;
}

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(GRANUM_TEST_DATA_DIR) / "bad_scenarios")) {
    const auto name = e.path().filename().string();
    if (e.path().extension() == ".toml" && name.find(".inc.") == std::string::npos) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("the malformed-scenario corpus has at least 20 cases", "[scenario][bad]") { CHECK(corpus().size() >= 20); }

TEST_CASE("every malformed scenario is refused with its message, its location and exit code 2", "[scenario][bad]") {
  for (const auto& f : corpus()) {
    const Case c = read_case(f);
    INFO("scenario: " << f.filename().string());
    REQUIRE_FALSE(c.expects.empty());
    const Outcome o = run_cli("check " + f.string());
    INFO("stderr:\n" << o.err);
    CHECK(o.code == 2);
    for (const auto& e : c.expects) CHECK_THAT(o.err, Catch::Contains(e));
    if (c.marker_line > 0) {
      CHECK_THAT(o.err, Catch::Contains(f.filename().string() + ":" + std::to_string(c.marker_line) + ":"));
    }
    CHECK_THAT(o.err, Catch::Contains("error:"));
  }
}

TEST_CASE("a refused run writes nothing: no output folder is created", "[scenario][bad]") {
  const fs::path out = fs::temp_directory_path() / ("granum_bad_scenario_run_out_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const fs::path f = fs::path(GRANUM_TEST_DATA_DIR) / "bad_scenarios" / "28_many_errors.toml";
  const Outcome o = run_cli("run " + f.string() + " --output " + out.string());
  CHECK(o.code == 2);
  CHECK_FALSE(fs::exists(out));
  // All four errors of the file are reported in one go.
  std::size_t count = 0;
  for (std::size_t pos = o.err.find(": error: "); pos != std::string::npos; pos = o.err.find(": error: ", pos + 1)) ++count;
  CHECK(count >= 4);
}

TEST_CASE("a bad --set override is reported at cli:--set with exit code 2", "[scenario][bad]") {
  const fs::path f = fs::path(GRANUM_TEST_DATA_DIR) / "scenarios" / "small_drum.toml";
  const Outcome o = run_cli("check " + f.string() + " --set 'interactions.\"wheat-wheat\".static_friction=-0.2'");
  CHECK(o.code == 2);
  CHECK_THAT(o.err, Catch::Contains("cli:--set") && Catch::Contains("static_friction") && Catch::Contains("out of range"));
  const Outcome o2 = run_cli("check " + f.string() + " --set walls.drum.rpm=fast");
  CHECK(o2.code == 2);
  CHECK_THAT(o2.err, Catch::Contains("walls.drum.rpm: expected float, got string"));
}

TEST_CASE("the valid small drum passes `granum check`", "[scenario]") {
  const fs::path f = fs::path(GRANUM_TEST_DATA_DIR) / "scenarios" / "small_drum.toml";
  const Outcome o = run_cli("check " + f.string());
  INFO(o.err);
  CHECK(o.code == 0);
}

TEST_CASE("a derived wall of another type replaces the base's table, of the same type it merges", "[scenario]") {
  // examples/wheat_drum/stl_drum/demo_stl.toml turns demo.toml's analytic [walls.drum] into type = "stl": without
  // the replacement rule the drum's inner_diameter, rpm, ... would be unknown keys of wall/stl.
  const fs::path ex = fs::path(GRANUM_TEST_DATA_DIR) / ".." / ".." / "examples" / "wheat_drum" / "stl_drum";
  const Outcome stl = run_cli("check " + (ex / "demo_stl.toml").string());
  INFO(stl.err);
  CHECK(stl.code == 0);
  // same type: merged key by key, so a typo in the derived table is still reported at its line
  const fs::path f = fs::temp_directory_path() / ("granum_merge_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(f);
    out << "extends = \"" << (ex / "demo_analytic_steel.toml").string() << "\"\n[walls.drum]\nrmp = 5.0\n";
  }
  const Outcome typo = run_cli("check " + f.string());
  fs::remove(f);
  CHECK(typo.code == 2);
  CHECK_THAT(typo.err, Catch::Contains(":3:1: error: walls.drum.rmp: unknown key") && Catch::Contains("did you mean 'rpm'"));
}

}  // namespace test_bad_scenarios_cases
