// `granum study run STUDY.toml`: the campaign (every design point a scenario run, resumable), then the response
// surface of each response over the finished points and, with goals, the desirability optimisation. Under mpirun
// the points are dealt over the ranks (campaign/run_farm.hpp); only the primary rank reports and fits.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "arguments.hpp"
#include "cli_common.hpp"
#include "error_contract.hpp"
#include "granum/campaign/campaign_analysis.hpp"
#include "granum/campaign/campaign_runner.hpp"
#include "granum/campaign/mpi_context.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStudyRunUsage =
    "usage: granum study run STUDY.toml [--output DIR] [--resume] [--force] [--jobs N] [--threads N] "
    "[--drop-failed] [--scenario FILE] [--set key=value]...\n";

OptionSpec study_run_options() {
  OptionSpec spec;
  spec.valued = {"output", "jobs", "threads", "scenario"};
  spec.repeatable = {"set"};  // applied to every point, after the study's own `set` list
  spec.flags = {"resume", "force", "drop-failed"};
  spec.short_names = {{"-o", "output"}, {"-j", "jobs"}};
  return spec;
}

int study_run(const Arguments& a) {
  if (a.positionals().empty()) throw ArgumentError("a STUDY.toml is needed");
  const std::string file = a.positionals().front();
  campaign::CampaignOptions opt;
  opt.resume = a.has("resume");
  opt.force = a.has("force");
  const bool drop_failed = a.has("drop-failed");
  if (const auto j = a.integer("jobs")) opt.jobs = static_cast<int>(*j);
  if (const auto t = a.integer("threads")) opt.threads_per_run = static_cast<int>(*t);
  auto spec = campaign::load_study(file);
  if (a.has("scenario")) spec.scenario = fs::absolute(a.value("scenario"));  // another base scenario, e.g. a demo profile
  spec.sets.insert(spec.sets.end(), a.values("set").begin(), a.values("set").end());
  const std::string output = a.value("output");
  opt.output = output.empty() ? fs::path("granum_study_" + fs::path(file).stem().string()) : fs::path(output);
  std::error_code ec;
  opt.granum_exe = fs::read_symlink("/proc/self/exe", ec);
  opt.progress = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  if (campaign::mpi_primary()) {
    fmt::print(stderr, "study {}: {} design points x {} replicates -> {}{}\n", file, spec.design.runs(),
               spec.replicates, opt.output.string(),
               campaign::mpi_size() > 1 ? fmt::format(" over {} MPI ranks", campaign::mpi_size()) : std::string());
  }
  const auto res = campaign::run_campaign(spec, opt);
  // Every rank holds the full table; one reports and fits, so the fit files have one writer.
  if (!campaign::mpi_primary()) return kOk;
  fmt::print("campaign: {} done now, {} already done, {} failed; table {}\n", res.done, res.skipped, res.failed,
             (opt.output / "results.csv").string());
  return campaign::analyse_campaign(spec, res, opt.output, drop_failed, std::cout, std::cerr).ok() ? kOk
                                                                                                 : kRuntimeFailure;
}

}  // namespace

int cmd_study_run(const std::vector<std::string>& args) {
  return under_contract({"study run", kStudyRunUsage, kRuntimeFailure}, [&args] {
    const Arguments a = Arguments::parse(args, study_run_options(), "study run");
    a.integer("jobs");  // checked here, before the MPI session
    a.integer("threads");
    campaign::MpiSession mpi;  // a no-op unless launched by mpirun
    return mpi.guard([&a] { return study_run(a); });
  });
}

}  // namespace granum::cli
