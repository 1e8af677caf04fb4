// Evidence for one candidate: joint refit (declared coefficients + strength), nested test, information criteria
// and the leave-one-condition-out RMSE of the model with the candidate on.
#include <algorithm>
#include <cmath>
#include <limits>

#include "granum/core/types.hpp"
#include "granum/study/distributions.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

void evaluate(CandidateResult& r, const SurrogateModel& m, const TraceData& d, const VariantFit& declared,
              const TraceOptions& o) {
  const Candidate& c = r.candidate;
  const int n = d.n();
  const ModelForm form = candidate_form(m, d, c);
  double ll1 = kNaN;
  if (c.is_linear()) {
    const VariantFit f = fit_variant(Variant{form.x, Transform{}, {}}, d.y, all_rows(n));
    if (f.lin.aliased[static_cast<std::size_t>(form.column)]) {
      r.status = "aliased with the declared model on these data (its column is a combination of declared terms)";
      return;
    }
    if (f.lin.df() <= 0) { r.status = "no residual degrees of freedom left with this candidate"; return; }
    r.strength = r.strength_used = f.lin.beta(form.column);
    r.strength_se = f.lin.std_error(form.column);
    const double tcrit = study::t_critical_two_sided(1.0 - o.level, f.lin.df());
    r.ci_low = r.strength - tcrit * r.strength_se;
    r.ci_high = r.strength + tcrit * r.strength_se;
    r.ci_method = "t";
    r.test = "F";
    r.df1 = 1;
    r.df2 = f.lin.df();
    r.statistic = (declared.lin.sse - f.lin.sse) / (f.lin.sse / f.lin.df());
    r.p_value = study::f_pvalue(std::max(0.0, r.statistic), 1, f.lin.df());
    ll1 = f.loglik;
  } else {
    const TransformProfile p = profile_transform(form.x, d.y, c.transform, all_rows(n), o.level, true);
    if (!p.valid) {
      r.status = c.transform == TransformKind::BoxCox ? "needs positive responses" : "not defined on these responses";
      return;
    }
    r.strength = p.strength;
    r.strength_used = form.profile ? p.strength : c.named_value;
    r.ci_low = p.ci_low; r.ci_high = p.ci_high;
    r.ci_low_open = p.low_open; r.ci_high_open = p.high_open;
    r.strength_se = kNaN;
    r.ci_method = "profile";
    r.test = "LR";
    r.df1 = 1;
    ll1 = p.loglik_max;
    if (std::isfinite(c.named_value)) {
      r.named_value_in_ci = c.named_value >= p.ci_low && c.named_value <= p.ci_high;
      // A named transform is the model at its named value, and is scored by its own likelihood there, not by the
      // family's maximum: a free power the data want (log ranked first at lambda-hat = 3) is not evidence for the
      // name. 2 (l(named) - l(off)) is at most the family's likelihood ratio, so its chi2(1) p value stays valid
      // (conservative) under the declared model.
      const VariantFit named = fit_variant(Variant{form.x, Transform{c.transform, c.named_value}, {}}, d.y, all_rows(n));
      ll1 = named.valid && std::isfinite(named.loglik) ? named.loglik : -std::numeric_limits<double>::infinity();
    }
    r.statistic = std::max(0.0, 2.0 * (ll1 - declared.loglik));
    // Calibrated like a nested F test on the residual df: for a linear candidate LR = n log(1 + F/df) exactly, and
    // on a small design (13 run means, 6 df) the chi2(1) limit would read noise as evidence; for large n the two
    // agree.
    const double df = n - declared.lin.rank - 1;
    r.p_value = df > 0 ? study::f_pvalue(df * std::expm1(r.statistic / n), 1, df) : chi2_1_pvalue(r.statistic);
    r.df2 = df;
  }
  // One extra parameter (the strength; for a named transform, the choice of the family) in both criteria.
  r.delta_aic = -2.0 * (ll1 - declared.loglik) + 2.0;
  r.delta_bic = -2.0 * (ll1 - declared.loglik) + std::log(static_cast<double>(n));
  bool est = true;
  const Eigen::VectorXd loo = loo_condition_predictions(form, d, est);
  r.loo_estimable = est;
  r.loo_rmse = est ? std::sqrt((d.y - loo).squaredNorm() / n) : std::numeric_limits<double>::infinity();
  r.loo_rmse_interpolated = est ? rmse_over(d, d.y - loo, interpolated_conditions(d)) : std::numeric_limits<double>::infinity();
  r.status = "ok";
  r.evaluated = true;
}

}  // namespace granum::trace::detail
