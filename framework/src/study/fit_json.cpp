#include "granum/study/fit_json.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/json_file.hpp"

namespace granum::study {

using granum::io::finite_or_null;
using nlohmann::json;

json fit_to_json(const ResponseSurfaceFit& fit) {
  const ResponseModel& m = fit.model;
  json j;
  j["response"] = m.response;
  j["factors"] = m.factors;
  j["coding"] = json::array();
  for (const auto& c : m.coding) j["coding"].push_back({{"name", c.name}, {"low", c.low}, {"high", c.high}});
  j["terms"] = json::array();
  for (const auto& t : m.terms) j["terms"].push_back(term_name(t, m.factors));
  j["aliased_terms"] = fit.aliased_terms;
  json cc = json::object();
  for (std::size_t t = 0; t < m.terms.size(); ++t)
    if (!m.aliased[t]) cc[term_name(m.terms[t], m.factors)] = m.coefficients(static_cast<long>(t));
  j["coefficients_coded"] = cc;
  json ca = json::object();
  for (const auto& [t, v] : m.actual_equation()) ca[term_name(t, m.factors)] = v;
  j["coefficients_actual"] = ca;
  j["coefficients"] = json::array();
  for (const auto& e : fit.estimates)
    j["coefficients"].push_back({{"term", e.term}, {"estimate", finite_or_null(e.estimate)},
                                 {"std_error", finite_or_null(e.std_error)}, {"t", finite_or_null(e.t)},
                                 {"p", finite_or_null(e.p)}, {"ci95_low", finite_or_null(e.ci95_low)},
                                 {"ci95_high", finite_or_null(e.ci95_high)}, {"vif", finite_or_null(e.vif)},
                                 {"aliased", e.aliased}});
  j["anova"] = json::array();
  for (const auto& r : fit.anova)
    j["anova"].push_back({{"source", r.source}, {"ss", finite_or_null(r.ss)}, {"df", r.df},
                          {"ms", finite_or_null(r.ms)}, {"f", finite_or_null(r.f)}, {"p", finite_or_null(r.p)}});
  j["r2"] = finite_or_null(fit.r2);
  j["adj_r2"] = finite_or_null(fit.adj_r2);
  j["pred_r2"] = finite_or_null(fit.pred_r2);
  j["press"] = finite_or_null(fit.press);
  j["adeq_precision"] = finite_or_null(fit.adeq_precision);
  j["cv_percent"] = finite_or_null(fit.cv_percent);
  j["std_dev"] = finite_or_null(fit.std_dev);
  j["mean"] = finite_or_null(fit.mean);
  j["n"] = fit.n;
  j["rank"] = fit.rank;
  json fmin = json::object(), fmax = json::object();
  for (int f = 0; f < m.k(); ++f) {
    fmin[m.factors[f]] = fit.x_actual.col(f).minCoeff();
    fmax[m.factors[f]] = fit.x_actual.col(f).maxCoeff();
  }
  j["factor_min"] = fmin;
  j["factor_max"] = fmax;
  j["response_min"] = fit.y.minCoeff();
  j["response_max"] = fit.y.maxCoeff();
  const ResidualDiagnostics& d = fit.diagnostics;
  j["diagnostics"] = json::array();
  for (int i = 0; i < fit.n; ++i) {
    json r{{"run", i + 1}, {"actual", fit.y(i)}, {"predicted", fit.fitted(i)}, {"residual", d.residual(i)},
           {"leverage", d.leverage(i)}, {"studentized_internal", finite_or_null(d.studentized_internal(i))},
           {"studentized_external", finite_or_null(d.studentized_external(i))},
           {"cooks_distance", finite_or_null(d.cooks_distance(i))}};
    for (int f = 0; f < m.k(); ++f) r[m.factors[f]] = fit.x_actual(i, f);
    j["diagnostics"].push_back(r);
  }
  j["warnings"] = fit.warnings;
  return j;
}

ResponseModel model_from_json(const json& j) {
  auto need = [&](const char* key) -> const json& {
    if (!j.contains(key)) throw std::invalid_argument(fmt::format("fit JSON has no '{}'", key));
    return j.at(key);
  };
  try {
    ResponseModel m;
    m.response = j.value("response", std::string());
    m.factors = need("factors").get<std::vector<std::string>>();
    for (const auto& c : need("coding"))
      m.coding.push_back(FactorCoding{c.at("name").get<std::string>(), c.at("low").get<double>(), c.at("high").get<double>()});
    if (m.coding.size() != m.factors.size()) throw std::invalid_argument("fit JSON: one coding per factor is needed");
    const json& cc = need("coefficients_coded");
    const auto names = need("terms").get<std::vector<std::string>>();
    m.coefficients = Eigen::VectorXd::Zero(static_cast<long>(names.size()));
    for (std::size_t t = 0; t < names.size(); ++t) {
      m.terms.push_back(parse_term(names[t], m.factors));
      const bool est = cc.contains(names[t]) && cc.at(names[t]).is_number();
      m.aliased.push_back(!est);
      if (est) m.coefficients(static_cast<long>(t)) = cc.at(names[t]).get<double>();
    }
    if (m.terms.empty() || !m.terms.front().is_intercept())
      throw std::invalid_argument("fit JSON: 'terms' must start with Intercept");
    return m;
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("fit JSON: {}", e.what()));
  }
}

json oneway_to_json(const OneWayAnova& a) {
  json j;
  j["groups"] = json::array();
  for (const auto& g : a.groups)
    j["groups"].push_back({{"name", g.name}, {"count", g.count}, {"sum", g.sum}, {"mean", g.mean},
                           {"variance", finite_or_null(g.variance)}});
  j["anova"] = json::array({
      {{"source", "Between Groups"}, {"ss", a.ss_between}, {"df", a.df_between}, {"ms", a.ms_between}, {"f", a.f},
       {"p", a.p}, {"f_crit", a.f_crit}},
      {{"source", "Within Groups"}, {"ss", a.ss_within}, {"df", a.df_within}, {"ms", a.ms_within}},
      {{"source", "Total"}, {"ss", a.ss_total}, {"df", a.df_total}},
  });
  j["f"] = a.f;
  j["p"] = a.p;
  j["f_crit"] = a.f_crit;
  j["alpha"] = a.alpha;
  return j;
}

}  // namespace granum::study
