// `granum run` and `granum check`: the arguments, read into run::RunOptions; the run itself is the library's
// (granum/run/run_scenario.hpp).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "arguments.hpp"
#include "cli_common.hpp"
#include "error_contract.hpp"
#include "granum/run/run_scenario.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRunUsage =
    "usage: granum run SCENARIO [--set key=value]... [--bed BED] [--output DIR] [--force] [--threads N]\n"
    "       granum run --restart CHECKPOINT [--output DIR] [--force] [--threads N]\n"
    "       granum check SCENARIO [--set key=value]...\n";

void print_report(const run::RunReport& r) {
  fmt::print("results ({}):\n", (r.dir / "results.json").string());
  for (const auto& [k, v] : r.record.results) fmt::print("  {:<32} {:.6g}\n", k, v);
  fmt::print("state digest: {}\n", r.record.state_digest);
  fmt::print("run folder: {}\n", r.dir.string());
}

OptionSpec run_options(bool check_only) {
  OptionSpec spec;
  spec.valued = {"output", "threads"};
  if (!check_only) spec.valued.insert(spec.valued.end(), {"bed", "restart"});
  spec.repeatable = {"set"};
  spec.flags = {"force", "help"};
  spec.short_names = {{"-o", "output"}, {"-h", "help"}};
  return spec;
}

// 0 means every usable CPU; the range is checked here so that a typo does not start 99999 threads.
int thread_count(const Arguments& a) {
  const auto t = try_integer(a.value("threads"));
  if (!t || *t < 0 || *t > 1024)
    throw ConfigError(SourceLocation{"cli", 0, 0}, "--threads", "expected an integer from 0 (all usable CPUs) to 1024");
  return static_cast<int>(*t);
}

run::RunOptions run_options_of(const std::vector<std::string>& args, const Arguments& a) {
  run::RunOptions opt;
  opt.command_line = "granum";
  for (const auto& item : args) opt.command_line += " " + item;
  for (const auto& s : a.values("set")) opt.overrides.push_back(parse_override(s));
  // --bed BED: the same as --set start.bed="BED", as an absolute path (a --set path is relative to the scenario)
  if (a.has("bed"))
    opt.overrides.push_back({"start.bed", nlohmann::json(fs::absolute(a.value("bed")).lexically_normal().string()).dump()});
  opt.output = a.value("output");
  opt.restart = a.value("restart");
  opt.force = a.has("force");
  if (a.has("threads")) opt.threads = thread_count(a);
  if (!a.positionals().empty()) opt.scenario = a.positionals().front();
  return opt;
}

}  // namespace

int cmd_run(const std::vector<std::string>& args, bool check_only, spdlog::logger& log) {
  // a run that fails for any other reason than its input is a failed run (3)
  return under_contract({check_only ? "check" : "run", kRunUsage, kRuntimeFailure}, [&]() -> int {
    const Arguments a = Arguments::parse(args, run_options(check_only), check_only ? "check" : "run");
    if (a.has("help")) {
      fmt::print("{}", kRunUsage);
      return kOk;
    }
    const run::RunOptions opt = run_options_of(args, a);
    if (opt.scenario.empty() && opt.restart.empty())
      throw ArgumentError(check_only ? "a SCENARIO is needed" : "a SCENARIO or --restart CHECKPOINT is needed");
    auto rt = make_runtime();
    if (check_only) {
      fmt::print("{}", run::check_scenario(opt, *rt, log));
      return kOk;
    }
    const run::RunReport report = run::run_scenario(opt, *rt, log);
    if (report.record.steps > 0 || !report.record.results.empty()) print_report(report);
    return report.status == run::RunStatus::ok ? kOk : kRuntimeFailure;
  });
}

}  // namespace granum::cli
