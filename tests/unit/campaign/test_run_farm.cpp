// The run farm and the campaign over it, with a fake `granum` (a shell script) in place of the simulation: the
// farm's contract is about processes, folders and records, so these tests need neither plugins nor a scenario run.
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "granum/campaign/campaign_runner.hpp"
#include "granum/campaign/mpi_context.hpp"
#include "granum/campaign/run_farm.hpp"

namespace fs = std::filesystem;
using namespace granum::campaign;

namespace {

// Acts on `--set mode=…`: done (default), check (results.json with a failure, exit 3), refuse (no results.json,
// exit 2), signal (kill -9 itself), silent (results.json without the result). The result `x` (and the campaign's
// `energy.kinetic_J`) echoes a --set value verbatim, so a test can check the values travel bit for bit. Every call
// appends the run folder to calls.txt; env.txt records any MPI launcher variable the run inherited.
const char* kFakeGranum = R"(#!/bin/sh
out=""; mode=done; x=0; calls="$(dirname "$0")/calls.txt"
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out="$2"; shift ;;
    --set) case "$2" in
             mode=*) mode="${2#mode=}" ;;
             x=*) x="${2#x=}" ;;
             *static_friction=*) x="${2#*=}" ;;
           esac; shift ;;
  esac
  shift
done
echo "$out" >> "$calls"
rm -rf "$out"; mkdir -p "$out"
env | grep -E '^(OMPI_|PMIX_|PMI_)' > "$out/env.txt"
case "$mode" in
  done)   printf '{"results": {"x": %s, "energy.kinetic_J": %s}, "failures": [], "wall_time_s": 0.5}\n' "$x" "$x" > "$out/results.json" ;;
  check)  printf '{"results": {"x": %s}, "failures": ["check failed: energy grew"], "wall_time_s": 0.5}\n' "$x" > "$out/results.json"; exit 3 ;;
  refuse) echo "error: restitution 1.1 is out of range" >&2; exit 2 ;;
  signal) kill -9 $$ ;;
  silent) printf '{"results": {}, "failures": [], "wall_time_s": 0.5}\n' > "$out/results.json" ;;
esac
exit 0
)";

struct FarmDir {
  fs::path root;
  fs::path exe;
  explicit FarmDir(const std::string& tag) {
    root = fs::temp_directory_path() / ("granum_farm_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    exe = root / "granum";
    std::ofstream(exe) << kFakeGranum;
    ::chmod(exe.c_str(), 0755);
  }
  FarmDir(const FarmDir&) = delete;
  FarmDir& operator=(const FarmDir&) = delete;
  ~FarmDir() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  FarmOptions options() const {
    FarmOptions o;
    o.output = root / "farm";
    o.granum_exe = exe;
    o.jobs = 2;
    o.threads_per_run = 1;
    return o;
  }
  std::vector<std::string> calls() const {
    std::vector<std::string> v;
    std::ifstream in(root / "calls.txt");
    for (std::string line; std::getline(in, line);) v.push_back(line);
    return v;
  }
};

RunRequest request(const std::string& name, const std::string& mode, const std::string& x = "0.25") {
  return RunRequest{name, "scenario.toml", {"mode=" + mode, "x=" + x}};
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("the farm runs every request and judges it by its results.json and its exit", "[farm]") {
  FarmDir d("judge");
  const std::vector<RunRequest> reqs = {request("a", "done", "0.30000000000000004"), request("b", "check"),
                                        request("c", "refuse"), request("d", "signal"), request("e", "silent")};
  auto opt = d.options();
  opt.required_results = {"x"};
  std::vector<std::size_t> finished, started;
  std::vector<std::string> lines;
  opt.on_finished = [&finished](std::size_t i, const RunOutcome&) { finished.push_back(i); };
  opt.on_started = [&started](std::size_t i) { started.push_back(i); };
  opt.progress = [&lines](const std::string& l) { lines.push_back(l); };
  const auto out = run_farm(reqs, opt);
  REQUIRE(out.size() == reqs.size());
  CHECK(out[0].status == "done");
  CHECK(out[0].results.at("x") == 0.30000000000000004);  // bit for bit
  CHECK(out[1].status == "failed");
  CHECK(out[1].error == "check failed: energy grew");
  CHECK(out[2].status == "failed");
  CHECK(out[2].error == "exit code 2: error: restitution 1.1 is out of range");
  CHECK(out[3].status == "failed");
  CHECK(out[3].error == "killed by signal 9");
  CHECK(out[4].status == "failed");
  CHECK(out[4].error.find("result 'x' not produced") != std::string::npos);
  for (const auto& o : out) {
    CHECK_FALSE(o.skipped);
    CHECK(o.rank == 0);
    CHECK(o.wall_time_s > 0);
  }
  CHECK(std::set<std::size_t>(finished.begin(), finished.end()).size() == reqs.size());
  CHECK(std::set<std::size_t>(started.begin(), started.end()).size() == reqs.size());
  CHECK(lines.size() == reqs.size());
  CHECK(d.calls().size() == reqs.size());
  // Each run logs into <output>/points/<name>.log, and the farm keeps a record of every outcome.
  CHECK(slurp(opt.output / "points" / "c.log").find("restitution 1.1") != std::string::npos);
  const auto again = read_farm_outcomes(reqs, opt.output);
  for (std::size_t i = 0; i < reqs.size(); ++i) {
    CHECK(again[i].status == out[i].status);
    CHECK(again[i].error == out[i].error);
    CHECK(again[i].results == out[i].results);
  }
}

TEST_CASE("a resumed farm never runs a done request again and retries the failed ones", "[farm]") {
  FarmDir d("resume");
  std::vector<RunRequest> reqs = {request("a", "done"), request("b", "refuse"), request("c", "done")};
  const auto opt = d.options();
  run_farm(reqs, opt);
  REQUIRE(d.calls().size() == 3);
  const auto stamp = fs::last_write_time(opt.output / "points" / "a" / "results.json");
  reqs[1] = request("b", "done");  // the cause of the failure is fixed
  const auto out = run_farm(reqs, opt);
  CHECK(out[0].skipped);
  CHECK(out[2].skipped);
  CHECK(out[0].status == "done");
  CHECK_FALSE(out[1].skipped);
  CHECK(out[1].status == "done");
  CHECK(d.calls().size() == 4);
  CHECK(fs::last_write_time(opt.output / "points" / "a" / "results.json") == stamp);
  // Without resume everything runs again.
  auto fresh = opt;
  fresh.resume = false;
  run_farm(reqs, fresh);
  CHECK(d.calls().size() == 7);
}

TEST_CASE("the runs a farm starts do not inherit the MPI launcher's variables", "[farm]") {
  FarmDir d("env");
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  ::setenv("PMIX_RANK", "1", 1);
  ::setenv("GRANUM_FARM_TEST_KEEP", "yes", 1);
  const auto out = run_farm({request("a", "done")}, d.options());
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("PMIX_RANK");
  ::unsetenv("GRANUM_FARM_TEST_KEEP");
  REQUIRE(out[0].status == "done");
  CHECK(slurp(d.options().output / "points" / "a" / "env.txt").empty());
  // Without an MpiSession this process is one rank, whatever the environment says.
  CHECK(mpi_size() == 1);
  CHECK(mpi_primary());
}

TEST_CASE("the farm refuses request names that are not plain, or twice the same", "[farm]") {
  FarmDir d("names");
  CHECK_THROWS_AS(run_farm({request("../x", "done")}, d.options()), std::invalid_argument);
  CHECK_THROWS_AS(run_farm({request("a", "done"), request("a", "done")}, d.options()), std::invalid_argument);
  CHECK_THROWS_AS(run_farm({request("a.log", "done")}, d.options()), std::invalid_argument);
  CHECK(d.calls().empty());
}

TEST_CASE("a campaign runs its points through the farm and resumes without running a done point", "[farm]") {
  FarmDir d("campaign");
  const auto spec = load_study(fs::path(GRANUM_TEST_DATA_DIR) / "studies" / "tiny_study.toml");
  CampaignOptions opt;
  opt.output = d.root / "campaign";
  opt.granum_exe = d.exe;
  opt.threads_per_run = 1;
  const auto res = run_campaign(spec, opt);
  const std::size_t n = spec.design.runs() * static_cast<std::size_t>(spec.replicates);
  REQUIRE(res.points.size() == n);
  CHECK(res.done == static_cast<int>(n));
  CHECK(res.skipped == 0);
  CHECK(d.calls().size() == n);
  const auto table = read_results(spec, opt.output);
  REQUIRE(table.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(table[i].status == "done");
    // The fake echoes factor A (static friction) as the response: the value went through --set and back exactly.
    CHECK(table[i].responses[0] == table[i].factors[0]);
    CHECK(fs::exists(opt.output / "points" / fmt::format("p{:03d}_r{}", table[i].point, table[i].replicate) /
                     "results.json"));
  }
  CHECK(fs::exists(opt.output / "design.csv"));
  // A second invocation must be told --resume, and then runs nothing.
  CHECK_THROWS(run_campaign(spec, opt));
  opt.resume = true;
  const auto again = run_campaign(spec, opt);
  CHECK(again.skipped == static_cast<int>(n));
  CHECK(again.done == 0);
  CHECK(d.calls().size() == n);
  CHECK(slurp(opt.output / "results.csv") == results_csv(spec, again.points));
}
