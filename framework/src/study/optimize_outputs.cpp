// The outputs of an optimisation: the readable report, the JSON and the contour plots.
#include <algorithm>
#include <filesystem>
#include <ostream>

#include <fmt/format.h>

#include "granum/study/optimize_workflow.hpp"
#include "granum/study/plots.hpp"
#include "study/workflow_files.hpp"

namespace granum::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string>& factors_of(const OptimizeRequest& rq) { return rq.fits.front().model.factors; }

// The factor values of a point and the prediction of every response there.
json optimum_point_json(const OptimizeRequest& rq, const Optimum& o, const Eigen::VectorXd& x) {
  const auto& factors = factors_of(rq);
  json p = json::object();
  for (std::size_t f = 0; f < factors.size(); ++f) p[factors[f]] = x(static_cast<long>(f));
  if (rq.fits.size() == 1) {
    p["predicted"] = rq.fits[0].model.predict(x);
  } else {
    json pr = json::object();
    for (std::size_t r = 0; r < rq.fits.size(); ++r) pr[o.goals[r].name] = rq.fits[r].model.predict(x);
    p["predicted"] = pr;
  }
  return p;
}

// Above the model's maximum (else below its minimum): the closest achievable point and value.
bool target_above(const Optimum& o, std::size_t r) { return o.goals[r].goal.target > o.extremes[r].max; }

std::string unreachable_message(const OptimizeRequest& rq, const Optimum& o, std::size_t r) {
  const auto& factors = factors_of(rq);
  const bool above = target_above(o, r);
  const Eigen::VectorXd& xc = above ? o.extremes[r].argmax : o.extremes[r].argmin;
  const double vc = above ? o.extremes[r].max : o.extremes[r].min;
  std::string where;
  for (std::size_t f = 0; f < factors.size(); ++f)
    where += fmt::format("{}{} = {:.4f}", f ? ", " : "", factors[f], xc(static_cast<long>(f)));
  return fmt::format("target {:g} is NOT reachable in the box: the model's {} is {:.4f}; closest achievable value {:.4f} at {}",
                     o.goals[r].goal.target, above ? "maximum" : "minimum", vc, vc, where);
}

json response_json(const OptimizeRequest& rq, const Optimum& o, std::size_t r) {
  const Extremes& e = o.extremes[r];
  json rj{{"name", o.goals[r].name}, {"model_min", e.min}, {"model_max", e.max},
          {"argmin", optimum_point_json(rq, o, e.argmin)}, {"argmax", optimum_point_json(rq, o, e.argmax)}};
  if (o.goals[r].goal.kind != GoalKind::Target) return rj;
  rj["target"] = o.goals[r].goal.target;
  rj["reachable"] = bool(o.reachable[r]);
  if (!o.reachable[r]) {
    rj["closest_achievable"] = optimum_point_json(rq, o, target_above(o, r) ? e.argmax : e.argmin);
    rj["message"] = unreachable_message(rq, o, r);
  }
  return rj;
}

json solutions_json(const OptimizeRequest& rq, const Optimum& o) {
  json s = json::array();
  for (std::size_t i = 0; i < o.solutions.size(); ++i) {
    json p = optimum_point_json(rq, o, o.solutions[i]);
    if (o.set_kind == Optimum::SetKind::BestDesirability) p["desirability"] = o.solution_desirability[i];
    s.push_back(p);
  }
  return s;
}

void report_responses(const OptimizeRequest& rq, const Optimum& o, std::ostream& out, std::ostream& warnings) {
  const auto& factors = factors_of(rq);
  out << fmt::format("Optimisation over");
  for (std::size_t f = 0; f < factors.size(); ++f)
    out << fmt::format(" {} in [{:g}, {:g}]", factors[f], o.box.lower(static_cast<long>(f)), o.box.upper(static_cast<long>(f)));
  out << "\n";
  for (std::size_t r = 0; r < o.goals.size(); ++r) {
    out << fmt::format("  {}: model range over the box [{:.4f}, {:.4f}]", o.goals[r].name, o.extremes[r].min, o.extremes[r].max);
    if (o.goals[r].goal.kind == GoalKind::Target) {
      out << fmt::format(", target {:g}", o.goals[r].goal.target);
      if (!o.reachable[r]) {
        const std::string msg = unreachable_message(rq, o, r);
        out << "\n  " << msg;
        out << std::flush;
        warnings << "warning: " << o.goals[r].name << ": " << msg << "\n";
      }
    }
    out << "\n";
  }
  const DesirabilitySolution& best = o.best();
  out << "\nBest (desirability " << fmt::format("{:.4f}", best.desirability) << "):";
  for (std::size_t f = 0; f < factors.size(); ++f) out << fmt::format(" {} = {:.4f}", factors[f], best.x(static_cast<long>(f)));
  for (std::size_t r = 0; r < o.goals.size(); ++r) out << fmt::format("  {} = {:.4f}", o.goals[r].name, best.responses[r]);
  out << "\n";
}

void report_solution_set(const OptimizeRequest& rq, const Optimum& o, std::ostream& out) {
  const auto& factors = factors_of(rq);
  if (o.set_kind == Optimum::SetKind::IsoLine) {
    out << fmt::format("\nSolution set: the iso-line {} = {:g} ({} points, length {:.4f}):", o.goals[0].name,
                       o.goals[0].goal.target, o.iso->points.size(), o.iso->length());
    for (int f = 0; f < 2; ++f)
      out << fmt::format("  {} spans [{:.4f}, {:.4f}]", factors[static_cast<std::size_t>(f)], o.iso->range_min(f), o.iso->range_max(f));
    out << "\n";
  } else if (o.set_kind == Optimum::SetKind::IsoSurface) {
    out << fmt::format("\nSolution set: {} points on the iso-surface\n", o.solutions.size());
  } else {
    out << fmt::format("\nSolutions with the best desirability: {}\n", o.solutions.size());
  }
  const std::size_t show = std::min<std::size_t>(o.solutions.size(), 25);
  for (std::size_t i = 0; i < show; ++i) {
    std::string line = " ";
    for (std::size_t f = 0; f < factors.size(); ++f) line += fmt::format(" {} = {:.4f}", factors[f], o.solutions[i](static_cast<long>(f)));
    if (rq.fits.size() == 1) line += fmt::format("  predicted {:.4f}", rq.fits[0].model.predict(o.solutions[i]));
    out << line << "\n";
  }
  if (o.solutions.size() > show) out << fmt::format("  ... ({} more in the JSON)\n", o.solutions.size() - show);
}

// A reference point (e.g. the paper's published optimum): its prediction and distance to the solution set.
void report_reference_point(const OptimizeRequest& rq, const Optimum& o, std::ostream& out) {
  if (!rq.reference_point) return;
  const auto& factors = factors_of(rq);
  const Eigen::VectorXd& x = *rq.reference_point;
  out << "\nReference point";
  for (std::size_t f = 0; f < factors.size(); ++f) out << fmt::format(" {} = {:.4f}", factors[f], x(static_cast<long>(f)));
  if (rq.fits.size() == 1) out << fmt::format(": predicted {:.4f}", rq.fits[0].model.predict(x));
  if (o.nearest)
    out << fmt::format("; nearest solution {} = {:.4f}, {} = {:.4f} at distance {:.4f}", factors[0], (*o.nearest)(0),
                       factors[1], (*o.nearest)(1), o.nearest_distance);
  out << "\n";
}

void write_optimum_plots(const OptimizeRequest& rq, const Optimum& o) {
  const auto& factors = factors_of(rq);
  const Eigen::VectorXd& best = o.best().x;
  std::vector<LabelledPoint> reference;
  if (rq.reference_point) {
    const Eigen::VectorXd& x = *rq.reference_point;
    reference.push_back({Eigen::Vector2d(x(0), x(1)),
                         fmt::format("point {} = {:g}, {} = {:g}", factors[0], x(0), factors[1], x(1))});
  }
  const std::size_t nr = rq.fits.size();
  ContourOptions co;  // a response without a target keeps the previous one's line
  for (std::size_t r = 0; r < nr; ++r) {
    if (o.goals[r].goal.kind == GoalKind::Target) co.targets = {o.goals[r].goal.target};
    co.marks = {Eigen::Vector2d(best(0), best(1))};
    co.marks_label = "best desirability";
    co.reference = reference;
    co.fixed = best;
    const fs::path p = fs::path(rq.plot_dir) / (nr == 1 ? "optimize_contour.svg" : fmt::format("optimize_contour_{}.svg", r + 1));
    granum::write_output_file(p, contour_svg(rq.fits[r].model, o.box, co));
  }
}

}  // namespace

json optimum_to_json(const OptimizeRequest& rq, const Optimum& o) {
  const auto& factors = factors_of(rq);
  json out;
  out["best"] = optimum_point_json(rq, o, o.best().x);
  out["best"]["desirability"] = o.best().desirability;
  out["box"] = json::object();
  for (std::size_t f = 0; f < factors.size(); ++f)
    out["box"][factors[f]] = {o.box.lower(static_cast<long>(f)), o.box.upper(static_cast<long>(f))};
  out["responses"] = json::array();
  for (std::size_t r = 0; r < o.goals.size(); ++r) out["responses"].push_back(response_json(rq, o, r));
  out["reachable"] = o.all_reachable();
  out["solutions"] = solutions_json(rq, o);
  if (o.iso) {
    json rng = json::object();
    for (int f = 0; f < 2; ++f) rng[factors[static_cast<std::size_t>(f)]] = {o.iso->range_min(f), o.iso->range_max(f)};
    out["solution_ranges"] = rng;
    out["solution_length"] = o.iso->length();
  }
  if (rq.reference_point) {
    json pj = optimum_point_json(rq, o, *rq.reference_point);
    if (o.nearest) {
      pj["nearest_solution"] = optimum_point_json(rq, o, Eigen::VectorXd(*o.nearest));
      pj["distance"] = o.nearest_distance;
    }
    out["point"] = pj;
  }
  return out;
}

void write_optimum_report(const OptimizeRequest& rq, const Optimum& o, std::ostream& out, std::ostream& warnings) {
  report_responses(rq, o, out, warnings);
  report_solution_set(rq, o, out);
  report_reference_point(rq, o, out);
}

void write_optimum_files(const OptimizeRequest& rq, const Optimum& o, std::ostream& out) {
  if (!rq.json.empty()) {
    granum::write_output_file(rq.json, optimum_to_json(rq, o).dump(2) + "\n");
    out << "\nwrote " << rq.json << "\n";
  }
  if (!rq.plot_dir.empty() && o.box.dims() >= 2) {
    write_optimum_plots(rq, o);
    out << "wrote plots to " << rq.plot_dir << "\n";
  }
}

}  // namespace granum::study
