#include "granum/study/report.hpp"

#include <cmath>

#include <fmt/format.h>

namespace granum::study {

namespace {
std::string num(double v, int dec) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, dec) : ""; }
std::string signed_num(double v) { return fmt::format("{}{:.6g}", v < 0 ? "- " : "+ ", std::abs(v)); }
}  // namespace

std::string format_p(double p) {
  if (!std::isfinite(p)) return "";
  if (p < 1e-4) return "< 0.0001";
  return fmt::format("{:.4f}", p);
}

std::string format_anova_table(const ResponseSurfaceFit& fit) {
  std::string s = fmt::format("ANOVA for {} ({} model terms, partial sum of squares - Type III)\n",
                              fit.model.response.empty() ? "response" : fit.model.response, fit.rank);
  s += fmt::format("{:<14}{:>14}{:>6}{:>14}{:>12}{:>12}\n", "Source", "Sum of Sq.", "df", "Mean Sq.", "F", "p-value");
  for (const auto& r : fit.anova) {
    std::string sig;
    if (std::isfinite(r.p) && r.source != "Lack of Fit") sig = r.p < 0.05 ? "  significant" : "";
    if (r.source == "Lack of Fit" && std::isfinite(r.p)) sig = r.p < 0.05 ? "  significant" : "  not significant";
    s += fmt::format("{:<14}{:>14}{:>6}{:>14}{:>12}{:>12}{}\n", r.source, num(r.ss, 4), num(r.df, 0), num(r.ms, 4),
                     num(r.f, 2), format_p(r.p), sig);
  }
  return s;
}

std::string format_fit_statistics(const ResponseSurfaceFit& fit) {
  return fmt::format(
      "Std. Dev. {:>10.4f}     R²              {:>10.4f}\n"
      "Mean      {:>10.4f}     Adjusted R²     {:>10.4f}\n"
      "C.V. %    {:>10.4f}     Predicted R²    {:>10.4f}\n"
      "PRESS     {:>10.4f}     Adeq Precision  {:>10.4f}\n",
      fit.std_dev, fit.r2, fit.mean, fit.adj_r2, fit.cv_percent, fit.pred_r2, fit.press, fit.adeq_precision);
}

std::string format_coefficients(const ResponseSurfaceFit& fit) {
  std::string s = fmt::format("{:<12}{:>14}{:>12}{:>12}{:>12}{:>12}{:>8}\n", "Term", "Coef (coded)", "Std. Err.",
                              "95% low", "95% high", "p-value", "VIF");
  for (const auto& e : fit.estimates) {
    if (e.aliased) {
      s += fmt::format("{:<12}{:>14}\n", e.term, "aliased");
      continue;
    }
    s += fmt::format("{:<12}{:>14.6g}{:>12.4g}{:>12.6g}{:>12.6g}{:>12}{:>8}\n", e.term, e.estimate, e.std_error,
                     e.ci95_low, e.ci95_high, format_p(e.p), num(e.vif, 2));
  }
  return s;
}

std::string format_equations(const ResponseSurfaceFit& fit) {
  const ResponseModel& m = fit.model;
  const std::string y = m.response.empty() ? "y" : m.response;
  std::string coded = "Final equation in terms of coded factors:\n  " + y + " =";
  for (std::size_t t = 0; t < m.terms.size(); ++t) {
    if (m.aliased[t]) continue;
    coded += fmt::format(" {}{}{}", signed_num(m.coefficients(static_cast<long>(t))),
                         m.terms[t].is_intercept() ? "" : " ", term_name(m.terms[t], m.factors) == "Intercept" ? "" : term_name(m.terms[t], m.factors));
  }
  std::string actual = "Final equation in terms of actual factors:\n  " + y + " =";
  for (const auto& [t, v] : m.actual_equation())
    actual += fmt::format(" {}{}{}", signed_num(v), t.is_intercept() ? "" : " ", t.is_intercept() ? "" : term_name(t, m.factors));
  std::string coding = "Coding:";
  for (const auto& c : m.coding)
    coding += fmt::format(" {} = ({} - {:g}) / {:g};", c.name, c.name, c.center(), c.half_range());
  return coded + "\n" + actual + "\n" + coding + "\n";
}

std::string format_diagnostics(const ResponseSurfaceFit& fit) {
  std::string s = fmt::format("{:>4}{:>12}{:>12}{:>11}{:>10}{:>11}{:>11}{:>10}\n", "Run", "Actual", "Predicted",
                              "Residual", "Leverage", "Int.Stud.", "Ext.Stud.", "Cook's D");
  const auto& d = fit.diagnostics;
  for (int i = 0; i < fit.n; ++i)
    s += fmt::format("{:>4}{:>12.4f}{:>12.4f}{:>11.4f}{:>10.3f}{:>11}{:>11}{:>10}\n", i + 1, fit.y(i), fit.fitted(i),
                     d.residual(i), d.leverage(i), num(d.studentized_internal(i), 3),
                     num(d.studentized_external(i), 3), num(d.cooks_distance(i), 3));
  return s;
}

std::string format_fit_report(const ResponseSurfaceFit& fit) {
  std::string s = format_anova_table(fit) + "\n" + format_fit_statistics(fit) + "\n" + format_coefficients(fit) +
                  "\n" + format_equations(fit) + "\n" + format_diagnostics(fit);
  for (const auto& w : fit.warnings) s += "warning: " + w + "\n";
  return s;
}

std::string format_oneway_report(const OneWayAnova& a, const std::string& title) {
  std::string s = title.empty() ? "" : title + "\n";
  s += fmt::format("{:<16}{:>7}{:>12}{:>12}{:>12}\n", "Group", "Count", "Sum", "Average", "Variance");
  for (const auto& g : a.groups)
    s += fmt::format("{:<16}{:>7}{:>12.4f}{:>12.4f}{:>12.4f}\n", g.name, g.count, g.sum, g.mean, g.variance);
  s += fmt::format("\n{:<16}{:>12}{:>5}{:>12}{:>10}{:>10}{:>10}\n", "Source", "SS", "df", "MS", "F", "p-value",
                   "F crit");
  s += fmt::format("{:<16}{:>12.4f}{:>5}{:>12.4f}{:>10.4f}{:>10}{:>10.4f}\n", "Between Groups", a.ss_between,
                   a.df_between, a.ms_between, a.f, format_p(a.p), a.f_crit);
  s += fmt::format("{:<16}{:>12.4f}{:>5}{:>12.4f}\n", "Within Groups", a.ss_within, a.df_within, a.ms_within);
  s += fmt::format("{:<16}{:>12.4f}{:>5}\n", "Total", a.ss_total, a.df_total);
  s += fmt::format("=> {} at alpha = {:g} (p = {:.4g})\n", a.p < a.alpha ? "significant" : "not significant", a.alpha, a.p);
  return s;
}

}  // namespace granum::study
