// `granum study run STUDY.toml`: the campaign (every design point a scenario run, resumable), then the response
// surface of each response over the finished points and, with goals, the desirability optimisation. Under mpirun
// the points are dealt over the ranks (campaign/run_farm.hpp); only the primary rank reports and fits.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "granum/campaign/campaign_runner.hpp"
#include "granum/campaign/mpi_context.hpp"
#include "granum/io/json_file.hpp"
#include "granum/study/fit_json.hpp"
#include "granum/study/model_terms.hpp"
#include "granum/study/response_surface.hpp"
#include "granum/study/study_cli.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

int study_run(Args& a) {
  std::string file, output, scenario;
  std::vector<std::string> sets;
  campaign::CampaignOptions opt;
  bool drop_failed = false;
  while (!a.done()) {
    const std::string s = a.next();
    auto value = [&]() {
      if (a.done()) throw ConfigError(SourceLocation{"cli", 0, 0}, s, "missing value after " + s);
      return a.next();
    };
    if (s == "--resume") {
      opt.resume = true;
    } else if (s == "--force") {
      opt.force = true;
    } else if (s == "--drop-failed") {
      drop_failed = true;
    } else if (s == "--output" || s == "-o") {
      output = value();
    } else if (s == "--jobs" || s == "-j") {
      opt.jobs = std::stoi(value());
    } else if (s == "--threads") {
      opt.threads_per_run = std::stoi(value());
    } else if (s == "--scenario") {
      scenario = value();  // another base scenario, e.g. the demo profile of the same drum
    } else if (s == "--set") {
      sets.push_back(value());  // applied to every point, after the study's own `set` list
    } else if (!s.empty() && s[0] == '-') {
      fmt::print(stderr, "granum study run: unknown option '{}'\n", s);
      return kBadInput;
    } else {
      file = s;
    }
  }
  if (file.empty()) {
    fmt::print(stderr,
               "usage: granum study run STUDY.toml [--output DIR] [--resume] [--force] [--jobs N] [--threads N] "
               "[--drop-failed] [--scenario FILE] [--set key=value]...\n");
    return kBadInput;
  }
  auto spec = campaign::load_study(file);
  if (!scenario.empty()) spec.scenario = fs::absolute(scenario);
  spec.sets.insert(spec.sets.end(), sets.begin(), sets.end());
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

  // Analysis over the finished points.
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
      const fs::path fj = opt.output / ("fit_" + spec.responses[r].name + ".json");
      io::write_json(fj, study::fit_to_json(fit));
      fmt::print("response {}: R2 = {:.4f}, adj R2 = {:.4f}, pred R2 = {:.4f}; fit written to {}\n",
                 spec.responses[r].name, fit.r2, fit.adj_r2, fit.pred_r2, fj.string());
      for (const auto& g : spec.goals) {
        if (g.response != spec.responses[r].name || g.goal != "target") continue;
        std::vector<std::string> args = {"optimize", fj.string(), "--target", fmt::format("{:.17g}", g.target),
                                         "--json", (opt.output / ("optimum_" + g.response + ".json")).string()};
        if (study::run_study_cli(args) != 0) rc = kRuntimeFailure;
      }
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: cannot fit response {}: {}\n", spec.responses[r].name, e.what());
      rc = kRuntimeFailure;
    }
  }
  return rc;
}

}  // namespace

int cmd_study_run(Args& a) {
  campaign::MpiSession mpi;  // a no-op unless launched by mpirun
  return mpi.guard([&a] { return study_run(a); });
}

}  // namespace granum::cli
