// Outputs of the simulation-backed trace: trace.json (the same stable keys as the surrogate trace where they mean
// the same thing: residual.significant, residual.p_value, ranking[], added, error_before, error_after,
// per_condition[]), a Markdown report and an SVG of measured vs predicted per condition.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/io/json_file.hpp"
#include "granum/study/plot_frame.hpp"
#include "granum/trace/simulation_trace.hpp"

namespace granum::trace {

using nlohmann::json;

namespace {
json json_number(double v) { return io::finite_or_null(v); }

json test_json(const SimResidualTest& t) {
  return {{"testable", t.testable}, {"significant", t.significant}, {"basis", t.basis}, {"chi2", json_number(t.chi2)},
          {"df1", t.df1}, {"df2", json_number(t.df2)}, {"f", json_number(t.f)}, {"p_value", json_number(t.p_value)}, {"message", t.message}};
}

json error_json(const SimError& e) {
  return {{"rmse", json_number(e.rmse)}, {"loo_rmse", json_number(e.loo_rmse)}, {"max_abs", json_number(e.max_abs)},
          {"pure_error_sd", json_number(e.pure_error_sd)}, {"pure_error_relative", json_number(e.relative)},
          {"loo_estimable", e.loo_estimable}, {"basis", e.basis}};
}

json params_json(const std::vector<std::string>& names, const std::vector<double>& v) {
  json j = json::object();
  for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) j[names[k]] = json_number(v[k]);
  return j;
}

std::string f3(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string("–"); }
std::string g4_or_dash(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("–"); }
}  // namespace

json sim_trace_to_json(const SimTraceResult& r) {
  json j;
  j["format"] = "granum.trace.simulation/1";
  j["response"] = r.response;
  j["parameters"] = r.parameter_names;
  j["n_observations"] = r.observations;
  j["n_conditions"] = r.measured_conditions;
  j["noise"] = {{"pure_error_sd", json_number(r.pure_error_sd)}, {"df_pure_error", r.df_pure_error},
                {"model_noise_sd", json_number(r.model_noise_sd)}, {"df_model_noise", r.df_model_noise},
                {"runs_per_mean", r.replicates}};
  j["calibration"] = {{"start", params_json(r.parameter_names, r.theta_start)},
                      {"before", params_json(r.parameter_names, r.theta_before)},
                      {"before_se", params_json(r.parameter_names, r.theta_before_se)},
                      {"after", params_json(r.parameter_names, r.theta_after)}};
  j["residual"] = test_json(r.residual_before);
  j["residual_linearised"] = test_json(r.residual_before_linearised);
  j["residual_after"] = test_json(r.residual_after);
  json ranking = json::array();
  for (const auto& c : r.ranking) {
    json e = {{"name", c.name}, {"kind", c.is_switch ? "switch" : "strength"}, {"status", c.status},
              {"evaluated", c.evaluated}};
    if (c.evaluated) {
      e["rank"] = c.rank;
      e["delta_bic"] = json_number(c.delta_bic);
      e["delta_aic"] = json_number(c.delta_aic);
      e["f"] = json_number(c.f);
      e["p_value"] = json_number(c.p_value);
      e["p_holm"] = json_number(c.p_holm);
      e["strength"] = json_number(c.strength);
      e["strength_se"] = json_number(c.strength_se);
      e["strength_ci"] = {json_number(c.ci_low), json_number(c.ci_high)};  // a switch: the share of its effect
      e["match"] = json_number(c.match);
      e["loo_rmse"] = json_number(c.loo_rmse);
      e["vif"] = json_number(c.vif);
      e["closest_parameter"] = c.closest_parameter;
      e["parameters"] = params_json(r.parameter_names, c.parameters);
    }
    ranking.push_back(e);
  }
  j["ranking"] = ranking;
  json pairs = json::array();
  for (const auto& p : r.not_separable)
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"cos", json_number(p.cos)}, {"separating_condition", p.separating_condition},
                     {"separation", json_number(p.separation)}, {"separation_z", json_number(p.separation_z)},
                     {"separated_by_measured", p.separated_by_measured}, {"advice", p.advice}});
  j["not_separable"] = pairs;
  j["added"] = r.added ? json(*r.added) : json(nullptr);
  j["confirmed"] = r.confirmed;
  if (r.added)
    j["added_strength"] = {{"value", json_number(r.added_strength)},
                           {"ci", {json_number(r.added_ci_low), json_number(r.added_ci_high)}},
                           {"kind", r.added_is_switch ? "switch" : "strength"}};
  j["error_before"] = error_json(r.error_before);
  j["error_after"] = error_json(r.error_after);
  j["error_before_linearised"] = error_json(r.error_before_linearised);
  j["error_after_linearised"] = error_json(r.error_after_linearised);
  json pc = json::array();
  for (const auto& c : r.conditions) {
    json e = {{"condition", c.label}, {"values", c.values}, {"measured", c.measured}, {"n", c.n},
              {"mean", json_number(c.mean)}, {"sd", json_number(c.sd)}, {"model_start", json_number(c.model_base)},
              {"predicted_before", json_number(c.sim_before)}, {"predicted_after", json_number(c.sim_after)},
              {"linearised_before", json_number(c.pred_before)}, {"linearised_after", json_number(c.pred_after)},
              {"residual_before", json_number(c.mean - c.sim_before)}, {"residual_after", json_number(c.mean - c.sim_after)},
              {"jacobian", params_json(r.parameter_names, c.jacobian)}};
    e["signature"] = params_json(r.candidate_names, c.signature);
    pc.push_back(e);
  }
  j["per_condition"] = pc;
  j["runs"] = {{"total", r.runs_total}, {"run_now", r.runs_now}, {"reused", r.runs_reused}, {"failed", r.runs_failed}};
  j["wall_time_s"] = r.wall_time_s;
  j["decision"] = r.decision;
  j["notes"] = r.notes;
  return j;
}

std::string sim_trace_to_markdown(const SimTraceResult& r, const std::string& title) {
  std::string s = "# " + title + "\n\n";
  s += "**Decision.** " + r.decision + "\n\n";
  s += fmt::format("Model: simulation-backed, response `{}`; {} measured conditions, {} observations; {} runs per "
                   "simulated mean. Noise: measurement pure-error sd {} (df {}), simulation run-to-run sd {} (df {}). "
                   "Runs: {} in all, {} run now, {} reused; {:.0f} s.\n\n",
                   r.response, r.measured_conditions, r.observations, r.replicates, g4_or_dash(r.pure_error_sd),
                   r.df_pure_error, g4_or_dash(r.model_noise_sd), r.df_model_noise, r.runs_total, r.runs_now, r.runs_reused,
                   r.wall_time_s);
  for (const auto& n : r.notes) s += "> note: " + n + "\n\n";
  s += "## 1. Calibration of the declared parameters\n\n| parameter | start | calibrated (± se) | with the added effect |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < r.parameter_names.size(); ++k)
    s += fmt::format("| {} | {} | {} ± {} | {} |\n", r.parameter_names[k], g4_or_dash(r.theta_start[k]), g4_or_dash(r.theta_before[k]),
                     g4_or_dash(r.theta_before_se[k]), g4_or_dash(r.theta_after[k]));
  auto test_line = [](const char* what, const SimResidualTest& t) {
    if (!t.testable) return fmt::format("- {}: not testable ({})\n", what, t.message);
    return fmt::format("- {} ({}): χ² = {:.3g} on {} df, F = {:.3g}, denominator df {:.3g}, p = {:.3g} — {}\n", what,
                       t.basis, t.chi2, t.df1, t.f, t.df2, t.p_value, t.significant ? "significant" : "not significant");
  };
  s += "\n## 2. Residual against measurement and simulation noise\n\n";
  s += test_line("declared model, linearised", r.residual_before_linearised);
  s += test_line("declared model, confirmation runs", r.residual_before);
  s += "\n| condition | measured mean ± sd (n) | simulated at start | calibrated (runs) | residual | after (runs) | residual after |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.conditions)
    s += fmt::format("| {}{} | {} | {} | {} | {} | {} | {} |\n", c.label, c.measured ? "" : " (probe)",
                     c.measured ? fmt::format("{} ± {} ({})", f3(c.mean), f3(c.sd), c.n) : std::string("not measured"),
                     f3(c.model_base), f3(c.sim_before), f3(c.mean - c.sim_before), f3(c.sim_after),
                     f3(c.mean - c.sim_after));
  s += "\n## 3. Candidates\n\n| rank | candidate | status | match | ΔBIC | p (Holm) | strength [95 % CI] | LOO RMSE | VIF vs declared |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.ranking)
    s += c.evaluated ? fmt::format("| {} | {} | {} | {:.2f} | {:.2f} | {} ({}) | {}{} [{}, {}] | {} | {} |\n", c.rank, c.name,
                                   c.status, c.match, c.delta_bic, g4_or_dash(c.p_value), g4_or_dash(c.p_holm),
                                   c.is_switch ? "switch, share " : "", g4_or_dash(c.strength), g4_or_dash(c.ci_low),
                                   g4_or_dash(c.ci_high), g4_or_dash(c.loo_rmse), g4_or_dash(c.vif))
                     : fmt::format("| – | {} | {} | | | | | | |\n", c.name, c.status);
  if (std::any_of(r.ranking.begin(), r.ranking.end(), [](const auto& c) { return c.is_switch; }))
    s += "\nA switch is an alternative, on or off: its ΔBIC and LOO RMSE are those of the declared model with it on "
         "(refitted); its share is the fraction of its effect the data ask for, which must contain 1.\n";
  if (!r.not_separable.empty()) {
    s += "\nNot separable on these conditions (near-collinear projected signatures):\n\n";
    for (const auto& p : r.not_separable)
      s += fmt::format("- {} and {} (cos {:.3f}): {}\n", p.a, p.b, p.cos, p.advice);
  }
  s += "\n## 4. Error before and after\n\n| | RMSE | LOO RMSE | max abs | RMSE / pure-error sd | basis |\n|---|---|---|---|---|---|\n";
  for (const auto& [name, e] : {std::pair<const char*, const SimError&>{"declared (calibrated)", r.error_before},
                                std::pair<const char*, const SimError&>{r.added ? "declared + added" : "(nothing added)", r.error_after}})
    s += fmt::format("| {} | {} | {} | {} | {} | {} |\n", name, g4_or_dash(e.rmse), g4_or_dash(e.loo_rmse), g4_or_dash(e.max_abs), g4_or_dash(e.relative), e.basis);
  s += "\n" + test_line("after", r.residual_after);
  s += "\nLOO RMSE is leave-one-condition-out through the linearised model; the other columns come from the "
       "confirmation runs when the basis says `simulated`.\n";
  return s;
}

std::string sim_residual_plot_svg(const SimTraceResult& r) {
  using study::PlotFrame;
  using study::SvgDocument;
  const int g = static_cast<int>(r.conditions.size());
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& c : r.conditions)
    for (double v : {c.mean - 2 * c.sd, c.mean + 2 * c.sd, c.sim_before, c.sim_after, c.model_base})
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double pad = 0.08 * (hi - lo + 1e-12);
  PlotFrame f{0.5, g + 0.5, lo - pad, hi + pad};
  f.width = std::max(420.0, 90.0 * g);
  SvgDocument doc(f.left + f.width + 190, f.top + f.height + 110);
  f.draw_axes(doc, "", r.response,
              r.added ? "Measured vs simulated: calibrated, and calibrated + " + *r.added : std::string("Measured vs simulated (calibrated; nothing added)"));
  for (int i = 0; i < g; ++i) {
    const auto& c = r.conditions[static_cast<std::size_t>(i)];
    const double x = i + 1;
    doc.text(f.px(x), f.top + f.height + 35, c.label + (c.measured ? "" : " (probe)"), 11, "middle");
    if (c.measured && std::isfinite(c.sd)) {
      doc.line(f.px(x - 0.18), f.py(c.mean - 2 * c.sd), f.px(x - 0.18), f.py(c.mean + 2 * c.sd), "#333", 1.5);
    }
    if (c.measured) doc.rect(f.px(x - 0.18) - 5, f.py(c.mean) - 5, 10, 10, "#333");
    if (std::isfinite(c.sim_before)) doc.circle(f.px(x), f.py(c.sim_before), 6, "#d62728");
    if (r.added && std::isfinite(c.sim_after)) doc.circle(f.px(x + 0.18), f.py(c.sim_after), 6, "#1f77b4");
  }
  const double lx = f.left + f.width + 20;
  doc.rect(lx - 5, f.top + 5, 10, 10, "#333");
  doc.text(lx + 12, f.top + 14, "measured (± 2 sd)", 12);
  doc.circle(lx, f.top + 30, 6, "#d62728");
  doc.text(lx + 12, f.top + 34, "declared, calibrated", 12);
  if (r.added) {
    doc.circle(lx, f.top + 50, 6, "#1f77b4");
    doc.text(lx + 12, f.top + 54, "+ " + *r.added, 12);
  }
  return doc.str();
}

}  // namespace granum::trace
