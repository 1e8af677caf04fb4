// `granum run` and `granum check`: the arguments, read into run::RunOptions; the run itself is the library's
// (granum/run/run_scenario.hpp).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>

#include "cli_common.hpp"
#include "granum/run/run_scenario.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

void run_usage(std::FILE* to = stderr) {
  fmt::print(to,
             "usage: granum run SCENARIO [--set key=value]... [--bed BED] [--output DIR] [--force] [--threads N]\n"
             "       granum run --restart CHECKPOINT [--output DIR] [--force] [--threads N]\n"
             "       granum check SCENARIO [--set key=value]...\n");
}

void print_report(const run::RunReport& r) {
  fmt::print("results ({}):\n", (r.dir / "results.json").string());
  for (const auto& [k, v] : r.record.results) fmt::print("  {:<32} {:.6g}\n", k, v);
  fmt::print("state digest: {}\n", r.record.state_digest);
  fmt::print("run folder: {}\n", r.dir.string());
}

}  // namespace

int cmd_run(Args& a, bool check_only, spdlog::logger& log) {
  run::RunOptions opt;
  opt.command_line = "granum";
  for (const auto& item : a.items) opt.command_line += " " + item;
  while (!a.done()) {
    const std::string s = a.next();
    auto value = [&](const char* o) {
      if (a.done()) throw ConfigError(SourceLocation{"cli", 0, 0}, o, std::string("missing value after ") + o);
      return a.next();
    };
    if (s == "--help" || s == "-h") {
      run_usage(stdout);
      return kOk;
    }
    if (s == "--set") {
      opt.overrides.push_back(parse_override(value("--set")));
    } else if (s.rfind("--set=", 0) == 0) {
      opt.overrides.push_back(parse_override(s.substr(6)));
    } else if (s == "--bed" && !check_only) {
      // the same as --set start.bed="BED", as an absolute path (a --set path is relative to the scenario)
      const std::string bed = fs::absolute(value("--bed")).lexically_normal().string();
      opt.overrides.push_back({"start.bed", nlohmann::json(bed).dump()});
    } else if (s == "--output" || s == "-o") {
      opt.output = value("--output");
    } else if (s == "--restart" && !check_only) {
      opt.restart = value("--restart");
    } else if (s == "--force") {
      opt.force = true;
    } else if (s == "--threads") {
      const std::string v = value("--threads");
      try {
        opt.threads = std::stoi(v);
      } catch (...) {
        opt.threads = -2;
      }
      if (opt.threads < 0 || opt.threads > 1024)
        throw ConfigError(SourceLocation{"cli", 0, 0}, "--threads", "expected an integer from 0 (all usable CPUs) to 1024");
    } else if (!s.empty() && s[0] == '-') {
      fmt::print(stderr, "granum: unknown option '{}'\n", s);
      run_usage();
      return kBadInput;
    } else if (opt.scenario.empty()) {
      opt.scenario = s;
    } else {
      fmt::print(stderr, "granum: more than one scenario given ('{}', '{}')\n", opt.scenario, s);
      return kBadInput;
    }
  }
  if (opt.scenario.empty() && opt.restart.empty()) {
    run_usage();
    return kBadInput;
  }
  auto rt = make_runtime();
  if (check_only) {
    fmt::print("{}", run::check_scenario(opt, *rt, log));
    return kOk;
  }
  const run::RunReport report = run::run_scenario(opt, *rt, log);
  if (report.record.steps > 0 || !report.record.results.empty()) print_report(report);
  return report.status == run::RunStatus::ok ? kOk : kRuntimeFailure;
}

}  // namespace granum::cli
