// Outlying conditions. A run that went wrong as a whole (a wrong setting, a bad batch: every replicate of it
// shifted together) leaves the spread within its condition alone and moves the condition mean. The
// observation-level test cannot see it: the fit follows the shifted mean part of the way and each observation's
// own residual stays small. So each condition mean is tested against the model fitted without that condition:
// the deletion residual r_c = ybar_c - xbar_c' b_(-c) has variance sigma^2 (1/n_c + xbar_c' (X'X)^-1_(-c) xbar_c)
// and, under the model, is independent of the pure error (the spread within conditions), so
// t_c = r_c / (s_PE sqrt(1/n_c + ...)) follows t on the pure-error df exactly; Bonferroni over the conditions
// tested keeps the family-wise false-alarm rate at alpha. With heteroscedastic noise the rows are weighted by the
// gate's weights 1/sigma^2(x) (then 1/n_c becomes 1/sum of the condition's weights).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

namespace {

// "A = 0.45, B = 0.15": a condition as the reader knows it (actual factor values).
std::string condition_text(const TraceData& d, int condition) {
  std::string s;
  for (std::size_t i = 0; i < d.factors.size(); ++i)
    s += fmt::format("{}{} = {:g}", i ? ", " : "", d.factors[i], d.conditions(condition, static_cast<long>(i)));
  return s;
}

// The saturated model of pure error (one mean per condition plus the non-factor columns, which vary within a
// condition), as the lack-of-fit test builds it.
Eigen::MatrixXd saturated_matrix(const TraceData& d, const ModelForm& f) {
  Eigen::MatrixXd sat = group_indicators(d.condition, d.groups());
  if (f.nonfactor.cols() > 0) {
    sat.conservativeResize(Eigen::NoChange, sat.cols() + f.nonfactor.cols());
    sat.rightCols(f.nonfactor.cols()) = f.nonfactor;
  }
  return sat;
}

// Deletion residual of one condition's (weighted) mean and its variance factor (times sigma^2), from the fit of
// the scaled rows without that condition; false when the model is not estimable without it (untestable there).
bool deletion_residual(const ModelForm& f, const Eigen::MatrixXd& xs, const Eigen::VectorXd& zs,
                       const Eigen::VectorXd& z, const Eigen::VectorXd& w, const TraceData& d, int condition,
                       int full_rank, double& residual, double& variance_factor) {
  const LinearFit fit = fit_linear_rows(xs, zs, d.rows_without(condition));
  if (fit.rank < full_rank) return false;
  double wsum = 0, rsum = 0;
  Eigen::VectorXd xbar = Eigen::VectorXd::Zero(f.x.cols());
  for (int r : d.rows_of(condition)) {
    const Eigen::VectorXd xr = f.x.row(r).transpose();
    wsum += w(r);
    rsum += w(r) * (z(r) - xr.dot(fit.beta));
    xbar += w(r) * xr;
  }
  xbar /= wsum;
  residual = rsum / wsum;
  variance_factor = 1.0 / wsum + xbar.dot(fit.xtx_inverse * xbar);
  return true;
}

std::string outlying_advice(const TraceData& d, const OutlyingCondition& c) {
  return fmt::format("the condition {} ({} observation{}) is outlying as a whole: its mean departs from the model "
                     "fitted without it by {:.4g} (t = {:.3g} on {:g} df > {:.3g}, Bonferroni p = {:.3g} over {} "
                     "conditions), while its own spread is ordinary: check how that run was made and re-run it "
                     "(more runs near it, or an effect fitted to it, would not mend a bad run)",
                     condition_text(d, c.condition), c.n, c.n == 1 ? "" : "s", c.residual, c.t, c.df, c.threshold,
                     c.p_bonferroni, c.tested);
}

}  // namespace

std::vector<OutlyingCondition> outlying_conditions(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                                                   const Eigen::VectorXd& weights, double alpha) {
  std::vector<OutlyingCondition> out;
  const Eigen::VectorXd w = weights.size() == d.n() ? weights : Eigen::VectorXd::Ones(d.n());
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::VectorXd& z = fit.z;
  const Eigen::MatrixXd xs = sw.asDiagonal() * f.x;
  const Eigen::VectorXd zs = sw.cwiseProduct(z);
  const LinearFit pe = fit_linear(sw.asDiagonal() * saturated_matrix(d, f), zs);
  if (pe.df() <= 0 || !(pe.sse > 0)) return out;  // no pure error: nothing to compare a condition mean with
  const double s2 = pe.sse / pe.df();
  const int full_rank = fit_linear(xs, zs).rank;
  std::vector<OutlyingCondition> tested;
  for (int g = 0; g < d.groups(); ++g) {
    OutlyingCondition c;
    double v = 0;
    if (!deletion_residual(f, xs, zs, z, w, d, g, full_rank, c.residual, v)) continue;
    c.condition = g;
    c.n = static_cast<int>(d.rows_of(g).size());
    c.sd = std::sqrt(s2 * v);
    c.t = c.residual / c.sd;
    c.df = pe.df();
    tested.push_back(c);
  }
  const int family = static_cast<int>(tested.size());
  if (family == 0) return out;
  const double threshold = study::t_critical_two_sided(alpha / family, pe.df());
  for (auto& c : tested) {
    if (!(std::abs(c.t) > threshold)) continue;
    c.threshold = threshold;
    c.tested = family;
    c.p_bonferroni = std::min(1.0, family * study::t_pvalue_two_sided(c.t, c.df));
    c.advice = outlying_advice(d, c);
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const OutlyingCondition& a, const OutlyingCondition& b) { return std::abs(a.t) > std::abs(b.t); });
  return out;
}

ConditionCheck condition_deletion_check(const CandidateResult& best, const SurrogateModel& m, const TraceData& d,
                                        const TraceOptions& o, int family, int condition) {
  ConditionCheck cc;
  cc.checked = true;
  cc.condition = condition;
  const TraceData rest = select_rows(d, d.rows_without(condition));
  const ModelForm f0 = declared_form(m, rest);
  const VariantFit fit0 = fit_form(f0, rest.y, all_rows(rest.n()), false);
  CandidateResult r;
  r.candidate = best.candidate;
  evaluate(r, m, rest, fit0, o);
  cc.p_without = r.evaluated ? r.p_value : 1.0;
  cc.p_holm_without = std::min(1.0, family * cc.p_without);
  cc.delta_bic_without = r.evaluated ? r.delta_bic : 0.0;
  cc.survives = r.evaluated && cc.p_holm_without < o.alpha && cc.delta_bic_without < 0;
  cc.message = fmt::format("without the outlying condition {} {} has p = {:.3g} (Holm {:.3g}), delta BIC = {:.3g}{}: "
                           "{}", condition_text(d, condition), best.candidate.name, cc.p_without, cc.p_holm_without,
                           cc.delta_bic_without, r.evaluated ? "" : " (not estimable)",
                           cc.survives ? "the evidence survives" : "the evidence rests on that condition");
  return cc;
}

LackOfFit lack_of_fit_without(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                              const std::vector<int>& conditions) {
  std::vector<int> keep;
  for (int i = 0; i < d.n(); ++i)
    if (std::find(conditions.begin(), conditions.end(), d.condition[static_cast<std::size_t>(i)]) == conditions.end())
      keep.push_back(i);
  const TraceData rest = select_rows(d, keep);
  const long k = static_cast<long>(keep.size());
  Eigen::MatrixXd x(k, f.x.cols()), nonfactor(k, f.nonfactor.cols());
  Eigen::VectorXd z(k);
  for (long i = 0; i < k; ++i) {
    const int r = keep[static_cast<std::size_t>(i)];
    x.row(i) = f.x.row(r);
    if (f.nonfactor.cols() > 0) nonfactor.row(i) = f.nonfactor.row(r);
    z(i) = fit.z(r);
  }
  return lack_of_fit(rest, x, z, nonfactor);
}

}  // namespace granum::trace::detail
