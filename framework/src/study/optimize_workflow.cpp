// `granum study optimize` as a library workflow: the fits, the goals with their limits, the desirability
// optimum and the solution set. The outputs are in optimize_outputs.cpp.
#include "granum/study/optimize_workflow.hpp"

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/json_file.hpp"
#include "granum/study/fit_json.hpp"

namespace granum::study {

using nlohmann::json;

namespace {

// Limits of one goal: given, else the model's range over the box widened to contain a target (d = 1 exactly on
// the iso-line, and an unreachable target still ranks points by closeness).
Goal goal_with_limits(const OptimizeGoal& og, const Extremes& ext) {
  Goal g;
  g.kind = og.kind;
  const bool target = g.kind == GoalKind::Target;
  if (target) g.target = og.target;
  g.lower = og.lower ? *og.lower : std::min(ext.min, target ? g.target : ext.min);
  g.upper = og.upper ? *og.upper : std::max(ext.max, target ? g.target : ext.max);
  if (target && !og.lower && !og.upper && g.upper == g.lower) g.upper = g.lower + 1;
  return g;
}

void trace_solution_set(const OptimizeRequest& rq, Optimum& o) {
  const int k = o.box.dims();
  const ResponseModel& m = rq.fits[0].model;
  const double target = o.goals[0].goal.target;
  if (k == 2) {
    IsoLineOptions io_opt;
    if (rq.spacing) io_opt.spacing = *rq.spacing;
    o.set_kind = Optimum::SetKind::IsoLine;
    o.iso = trace_iso_line([&](const Eigen::Vector2d& p) { return m.predict(Eigen::VectorXd(p)); }, o.box, target, io_opt);
    for (const auto& p : o.iso->points) o.solutions.push_back(Eigen::VectorXd(p));
  } else {
    o.set_kind = Optimum::SetKind::IsoSurface;
    o.solutions = iso_surface_points([&](const Eigen::VectorXd& x) { return m.predict(x); },
                                     [&](const Eigen::VectorXd& x) { return m.gradient(x); }, o.box, target);
  }
}

void best_desirability_set(Optimum& o) {
  o.set_kind = Optimum::SetKind::BestDesirability;
  const double best = o.best().desirability;
  for (const auto& s : o.ranked)
    if (s.desirability >= best - 1e-6 && s.desirability > 0) {
      o.solutions.push_back(s.x);
      o.solution_desirability.push_back(s.desirability);
    }
}

}  // namespace

FitFile fit_file_from_json(const json& j, const std::string& path) {
  FitFile f;
  f.path = path;
  try {
    f.model = model_from_json(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}:1:1: error: {}", path, e.what()));
  }
  const int k = f.model.k();
  f.design_box = Box{Eigen::VectorXd(k), Eigen::VectorXd(k)};
  for (int i = 0; i < k; ++i) {
    const std::string& name = f.model.factors[static_cast<std::size_t>(i)];
    const FactorCoding& c = f.model.coding[static_cast<std::size_t>(i)];
    f.design_box.lower(i) = j.contains("factor_min") ? j["factor_min"].value(name, c.decode(-1)) : c.decode(-1);
    f.design_box.upper(i) = j.contains("factor_max") ? j["factor_max"].value(name, c.decode(1)) : c.decode(1);
  }
  return f;
}

std::vector<FitFile> read_fit_files(const std::vector<std::string>& paths) {
  std::vector<FitFile> fits;
  for (const auto& p : paths) {
    fits.push_back(fit_file_from_json(io::read_json(p), p));
    if (fits.back().model.factors != fits.front().model.factors)
      throw std::invalid_argument(fmt::format("{}:1:1: error: the fits do not share the same factors", p));
  }
  return fits;
}

bool Optimum::all_reachable() const { return std::all_of(reachable.begin(), reachable.end(), [](bool r) { return r; }); }

Optimum optimize(const OptimizeRequest& rq) {
  if (rq.fits.empty()) throw std::invalid_argument("optimize: no fit given");
  if (rq.goals.size() != rq.fits.size())
    throw std::invalid_argument(fmt::format("optimize: {} goals for {} fits", rq.goals.size(), rq.fits.size()));
  Optimum o;
  o.box = rq.box ? *rq.box : rq.fits.front().design_box;
  for (std::size_t r = 0; r < rq.fits.size(); ++r) {
    const ResponseModel& m = rq.fits[r].model;
    auto f = [m](const Eigen::VectorXd& x) { return m.predict(x); };
    o.extremes.push_back(function_extremes(f, o.box));
    const Goal g = goal_with_limits(rq.goals[r], o.extremes.back());
    o.reachable.push_back(g.kind != GoalKind::Target ||
                          (g.target >= o.extremes.back().min - 1e-9 && g.target <= o.extremes.back().max + 1e-9));
    o.goals.push_back(ResponseGoal{m.response.empty() ? rq.fits[r].path : m.response, f, g});
  }
  o.ranked = maximize_desirability(o.goals, o.box);
  const bool single_target = rq.fits.size() == 1 && o.goals[0].goal.kind == GoalKind::Target;
  if (single_target && o.all_reachable()) trace_solution_set(rq, o);
  else best_desirability_set(o);
  if (rq.reference_point && o.iso && o.box.dims() == 2) {
    const Eigen::VectorXd& x = *rq.reference_point;
    Eigen::Vector2d q;
    double d = 0;
    if (nearest_on_iso_line(*o.iso, Eigen::Vector2d(x(0), x(1)), q, d)) {
      o.nearest = q;
      o.nearest_distance = d;
    }
  }
  return o;
}

Optimum run_optimize(const OptimizeRequest& request, std::ostream& out, std::ostream& warnings) {
  Optimum o = optimize(request);
  write_optimum_report(request, o, out, warnings);
  write_optimum_files(request, o, out);
  return o;
}

}  // namespace granum::study
