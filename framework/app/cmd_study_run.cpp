// `granum study run STUDY.toml`: the campaign (every design point a scenario run, resumable), then the response
// surface of each response over the finished points and, with goals, the desirability optimisation. Under mpirun
// the points are dealt over the ranks (campaign/run_farm.hpp); only the primary rank reports and fits.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "arguments.hpp"
#include "cli_common.hpp"
#include "granum/campaign/campaign_runner.hpp"
#include "granum/campaign/mpi_context.hpp"
#include "granum/io/json_file.hpp"
#include "granum/study/fit_json.hpp"
#include "granum/study/model_terms.hpp"
#include "granum/study/response_surface.hpp"
#include "granum/study/optimize_workflow.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

void study_run_usage() {
  fmt::print(stderr,
             "usage: granum study run STUDY.toml [--output DIR] [--resume] [--force] [--jobs N] [--threads N] "
             "[--drop-failed] [--scenario FILE] [--set key=value]...\n");
}

OptionSpec study_run_options() {
  OptionSpec spec;
  spec.valued = {"output", "jobs", "threads", "scenario"};
  spec.repeatable = {"set"};  // applied to every point, after the study's own `set` list
  spec.flags = {"resume", "force", "drop-failed"};
  spec.short_names = {{"-o", "output"}, {"-j", "jobs"}};
  return spec;
}

// The optimum of each response with a target goal, from its fit: the report on stdout, optimum_NAME.json.
int optimise_targets(const campaign::StudySpec& spec, const study::ResponseSurfaceFit& fit, const fs::path& fit_json,
                     const fs::path& output) {
  int rc = kOk;
  for (const auto& g : spec.goals) {
    if (g.response != fit.model.response || g.goal != "target") continue;
    study::OptimizeRequest rq;
    rq.fits = {study::fit_file_from_json(study::fit_to_json(fit), fit_json.string())};
    rq.goals = {study::OptimizeGoal{study::GoalKind::Target, g.target, std::nullopt, std::nullopt}};
    rq.json = (output / ("optimum_" + g.response + ".json")).string();
    try {
      study::run_optimize(rq, std::cout, std::cerr);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: cannot optimise response {}: {}\n", g.response, e.what());
      rc = kRuntimeFailure;
    }
  }
  return rc;
}

// The response surface of each response over the finished points (failed ones refused unless --drop-failed),
// fit_NAME.json, and the optimum of each target goal.
int analyse_points(const campaign::StudySpec& spec, const campaign::CampaignResult& res, const fs::path& output,
                   bool drop_failed) {
  std::vector<const campaign::PointResult*> rows;
  std::vector<std::string> failed;
  for (const auto& p : res.points) {
    if (p.status == "done") {
      rows.push_back(&p);
    } else {
      failed.push_back(fmt::format("p{:03d}_r{} ({})", p.point, p.replicate, p.error));
    }
  }
  if (!failed.empty() && !drop_failed) {
    fmt::print(stderr,
               "error: {} point(s) failed; refusing to fit on an incomplete design (re-run with --resume, or "
               "analyse without them with --drop-failed):\n",
               failed.size());
    for (const auto& f : failed) fmt::print(stderr, "  {}\n", f);
    return kRuntimeFailure;
  }
  if (!failed.empty()) {
    fmt::print(stderr, "warning: fitting without {} failed point(s):\n", failed.size());
    for (const auto& f : failed) fmt::print(stderr, "  {}\n", f);
  }
  std::vector<std::string> names;
  for (const auto& f : spec.factors) names.push_back(f.name);
  std::vector<study::FactorCoding> coding;
  for (const auto& f : spec.factors) coding.push_back({f.name, f.low, f.high});
  Eigen::MatrixXd x(static_cast<long>(rows.size()), static_cast<long>(spec.factors.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < spec.factors.size(); ++k) x(static_cast<long>(i), static_cast<long>(k)) = rows[i]->factors[k];
  int rc = kOk;
  for (std::size_t r = 0; r < spec.responses.size(); ++r) {
    Eigen::VectorXd y(static_cast<long>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) y(static_cast<long>(i)) = rows[i]->responses[r];
    const auto terms = study::parse_model(spec.model, names);
    try {
      auto fit = study::fit_response_surface(x, y, names, coding, terms);
      fit.model.response = spec.responses[r].name;
      const fs::path fj = output / ("fit_" + spec.responses[r].name + ".json");
      io::write_json(fj, study::fit_to_json(fit));
      fmt::print("response {}: R2 = {:.4f}, adj R2 = {:.4f}, pred R2 = {:.4f}; fit written to {}\n",
                 spec.responses[r].name, fit.r2, fit.adj_r2, fit.pred_r2, fj.string());
      if (optimise_targets(spec, fit, fj, output) != kOk) rc = kRuntimeFailure;
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: cannot fit response {}: {}\n", spec.responses[r].name, e.what());
      rc = kRuntimeFailure;
    }
  }
  return rc;
}

int study_run(const Arguments& a) {
  if (a.positionals().empty()) {
    study_run_usage();
    return kBadInput;
  }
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
  return analyse_points(spec, res, opt.output, drop_failed);
}

}  // namespace

int cmd_study_run(const std::vector<std::string>& args) {
  Arguments a;
  try {
    a = Arguments::parse(args, study_run_options(), "study run");
    a.integer("jobs");  // checked here, before the MPI session
    a.integer("threads");
  } catch (const ArgumentError& e) {
    fmt::print(stderr, "granum study run: error: {}\n", e.what());
    study_run_usage();
    return kBadInput;
  }
  campaign::MpiSession mpi;  // a no-op unless launched by mpirun
  return mpi.guard([&a] { return study_run(a); });
}

}  // namespace granum::cli
