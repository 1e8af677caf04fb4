// `granum study optimize FIT.json[,FIT2.json] --target VALUE[,...] ...`: the fits read, the per-response lists,
// box and reference point turned into a study::OptimizeRequest.
#include <algorithm>
#include <iostream>

#include <fmt/format.h>

#include "granum/study/optimize_workflow.hpp"
#include "study_commands.hpp"

namespace granum::cli {

namespace {

OptionSpec optimize_options() {
  OptionSpec spec;
  spec.valued = {"target", "goal", "lower", "upper", "range", "point", "spacing", "json", "plot-dir"};
  return spec;
}

study::GoalKind goal_kind(const std::string& s) {
  if (s == "target") return study::GoalKind::Target;
  if (s == "maximize" || s == "max") return study::GoalKind::Maximize;
  if (s == "minimize" || s == "min") return study::GoalKind::Minimize;
  if (s == "range" || s == "in-range") return study::GoalKind::InRange;
  if (s == "none") return study::GoalKind::None;
  throw ArgumentError(fmt::format("--goal: unknown goal '{}'", s));
}

// A comma-separated option with one value per fit, or none.
std::vector<std::string> per_response(const Arguments& a, const std::string& key, std::size_t fits) {
  std::vector<std::string> v;
  if (a.has(key)) v = split_list(a.value(key));
  if (!v.empty() && v.size() != fits)
    throw ArgumentError(fmt::format("--{} needs {} comma-separated values (one per fit)", key, fits));
  return v;
}

std::vector<study::OptimizeGoal> goals_of(const Arguments& a, std::size_t fits) {
  const auto targets = per_response(a, "target", fits), goals = per_response(a, "goal", fits),
             lowers = per_response(a, "lower", fits), uppers = per_response(a, "upper", fits);
  if (targets.empty() && goals.empty()) throw ArgumentError("'optimize' needs --target (or --goal)");
  std::vector<study::OptimizeGoal> out(fits);
  for (std::size_t r = 0; r < fits; ++r) {
    study::OptimizeGoal& g = out[r];
    g.kind = goals.empty() ? study::GoalKind::Target : goal_kind(goals[r]);
    if (g.kind == study::GoalKind::Target) {
      if (targets.empty() || targets[r].empty()) throw ArgumentError("a target goal needs --target");
      g.target = parse_number(targets[r], "--target");
    }
    if (!lowers.empty()) g.lower = parse_number(lowers[r], "--lower");
    if (!uppers.empty()) g.upper = parse_number(uppers[r], "--upper");
  }
  return out;
}

// --range A=0:0.6,B=0:0.6 over the design's box: the factors named get that range.
study::Box factor_box(const Arguments& a, const study::FitFile& fit) {
  study::Box box = fit.design_box;
  if (!a.has("range")) return box;
  const auto& factors = fit.model.factors;
  const auto m = key_values(a.value("range"), "range");
  check_factor_keys(m, factors, "range");
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const auto it = m.find(factors[f]);
    if (it == m.end()) continue;
    const auto lh = split_list(it->second, ':');
    if (lh.size() != 2) throw ArgumentError(fmt::format("--range: '{}' is not LOW:HIGH", it->second));
    const long i = static_cast<long>(f);
    box.lower(i) = parse_number(lh[0], "--range");
    box.upper(i) = parse_number(lh[1], "--range");
    if (!(box.upper(i) > box.lower(i))) throw ArgumentError(fmt::format("--range: empty range for {}", factors[f]));
  }
  return box;
}

// --point A=0.15,B=0.36: every factor, actual units.
Eigen::VectorXd reference_point(const std::string& s, const std::vector<std::string>& factors) {
  const auto m = key_values(s, "point");
  check_factor_keys(m, factors, "point");
  Eigen::VectorXd x(static_cast<long>(factors.size()));
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (!m.count(factors[f])) throw ArgumentError(fmt::format("--point needs a value for {}", factors[f]));
    x(static_cast<long>(f)) = parse_number(m.at(factors[f]), "--point");
  }
  return x;
}

}  // namespace

int study_optimize(const std::vector<std::string>& args) {
  const Arguments a = Arguments::parse(args, optimize_options(), "optimize");
  study::OptimizeRequest rq;
  rq.fits = study::read_fit_files(split_list(study_input(a)));
  rq.goals = goals_of(a, rq.fits.size());
  rq.box = factor_box(a, rq.fits.front());
  if (a.has("point")) rq.reference_point = reference_point(a.value("point"), rq.fits.front().model.factors);
  rq.spacing = a.number("spacing");
  rq.json = a.value("json");
  rq.plot_dir = a.value("plot-dir");
  study::run_optimize(rq, std::cout, std::cerr);
  return kOk;
}

}  // namespace granum::cli
