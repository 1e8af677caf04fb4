// Unexplained discrepancy: when the residual stays significant and no candidate explains it, the trace says so
// with a size and a place instead of forcing a named effect. Size: the RMS of the condition-mean residuals beyond
// what pure error alone would give; place: the conditions with the largest standardised residuals,
// z_c = r_c / (s_PE sqrt(1/n_c - h_c)), h_c the leverage of the condition's prediction. When some of those
// conditions are outlying as a whole (condition_outliers.cpp), the advice is to re-run them first, not to add runs
// near them: the lack of fit without them says whether anything beyond those runs is left.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

Unexplained unexplained_discrepancy(const TraceData& d, const ModelForm& f, const VariantFit& fit,
                                    const std::vector<ConditionRow>& rows, bool after, int keep,
                                    const std::vector<OutlyingCondition>& outlying, double alpha) {
  Unexplained u;
  u.present = true;
  const LinearFit pe = fit_linear(group_indicators(d.condition, d.groups()), d.y);
  const double s_pe = pe.df() > 0 ? std::sqrt(pe.sse / pe.df()) : 0.0;
  const Eigen::VectorXd h = leverages(f.x, fit.lin);
  const Eigen::VectorXd hc = condition_means(d, h);
  double ss = 0;
  for (std::size_t g = 0; g < rows.size(); ++g) {
    const double r = after ? rows[g].residual_after : rows[g].residual_before;
    ss += rows[g].n * r * r;
    DiscrepancyLocation l;
    l.condition = static_cast<int>(g);
    l.x = rows[g].x;
    l.residual = r;
    const double v = std::max(1e-12, 1.0 / rows[g].n - hc(static_cast<long>(g)));
    l.z = s_pe > 0 ? r / (s_pe * std::sqrt(v)) : 0.0;
    u.where.push_back(l);
  }
  const double df_lof = static_cast<double>(d.groups()) - fit.lin.rank;
  u.size_rms = std::sqrt(std::max(0.0, ss - std::max(0.0, df_lof) * s_pe * s_pe) / d.n());
  u.size_relative = s_pe > 0 ? u.size_rms / s_pe : 0.0;
  std::stable_sort(u.where.begin(), u.where.end(),
                   [](const DiscrepancyLocation& a, const DiscrepancyLocation& b) { return std::abs(a.z) > std::abs(b.z); });
  if (static_cast<int>(u.where.size()) > keep) u.where.resize(static_cast<std::size_t>(keep));
  std::string where;
  for (const auto& l : u.where) {
    std::string p;
    for (std::size_t i = 0; i < d.factors.size(); ++i)
      p += fmt::format("{}{} = {:g}", i ? ", " : "", d.factors[i], l.x(static_cast<long>(i)));
    where += fmt::format("{}({}: residual {:.3g}, z = {:.3g})", where.empty() ? "" : "; ", p, l.residual, l.z);
  }
  const std::string size = fmt::format("unexplained discrepancy of RMS {:.3g} ({:.3g} x pure-error sd) beyond "
                                       "replicate noise, largest at {}", u.size_rms, u.size_relative, where);
  if (outlying.empty()) {
    u.advice = size + "; none of the candidates explains it: add runs near these conditions or consider effects "
                      "outside the candidate list";
    return u;
  }
  std::vector<int> bad;
  for (const auto& c : outlying) bad.push_back(c.condition);
  const LackOfFit rest = lack_of_fit_without(f, fit, d, bad);
  u.p_without_outlying = rest.testable ? rest.p_value : std::numeric_limits<double>::quiet_NaN();
  const std::string them = outlying.size() == 1 ? "that condition" : "those conditions";
  u.advice = size + "; it is carried by conditions outlying as a whole: " + outlying_summary(d, outlying) +
             "; without " + them + " the lack of fit is " +
             (!rest.testable ? std::string("not testable")
              : rest.p_value < alpha ? fmt::format("still significant (p = {:.3g}): more is missing than {}; add runs "
                                                   "near these conditions or consider effects outside the candidate "
                                                   "list", rest.p_value, them)
                                     : fmt::format("within noise (p = {:.3g})", rest.p_value));
  return u;
}

}  // namespace granum::trace::detail
