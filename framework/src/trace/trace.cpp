// The trace loop: declared fit -> residual test -> candidate evidence and signatures -> separability -> add only
// with a leave-one-condition-out improvement -> errors before and after.
#include "granum/trace/trace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "trace/trace_internal.hpp"

namespace granum::trace {

using namespace detail;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Evidence for one candidate: joint refit (declared coefficients + strength), nested test, information criteria.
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
    r.statistic = std::max(0.0, 2.0 * (p.loglik_max - declared.loglik));
    r.p_value = chi2_1_pvalue(r.statistic);
    r.df1 = 1; r.df2 = kNaN;
    ll1 = p.loglik_max;
    if (std::isfinite(c.named_value)) r.named_value_in_ci = c.named_value >= p.ci_low && c.named_value <= p.ci_high;
  }
  // One extra parameter (the strength) in both criteria.
  r.delta_aic = -2.0 * (ll1 - declared.loglik) + 2.0;
  r.delta_bic = -2.0 * (ll1 - declared.loglik) + std::log(static_cast<double>(n));
  bool est = true;
  const Eigen::VectorXd loo = loo_condition_predictions(form, d, est);
  r.loo_estimable = est;
  r.loo_rmse = est ? std::sqrt((d.y - loo).squaredNorm() / n) : std::numeric_limits<double>::infinity();
  r.evaluated = true;
}

bool is_factor_only(const Candidate& c) { return c.kind == CandidateKind::Term || c.kind == CandidateKind::Transform; }

std::string point_text(const std::vector<std::string>& f, const Eigen::VectorXd& x) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{}{} = {:g}", i ? ", " : "", f[i], x(static_cast<long>(i)));
  return s;
}
}  // namespace

TraceResult run_trace(const TraceData& d, const SurrogateModel& m, const std::vector<Candidate>& candidates,
                      const TraceOptions& o) {
  TraceResult R;
  R.factors = d.factors;
  R.response = d.response;
  R.declared_terms = m.term_names();
  R.n = d.n();
  R.conditions = d.groups();
  R.alpha = o.alpha;
  if (static_cast<int>(m.terms.size()) > d.groups())
    throw std::invalid_argument(fmt::format("the declared model has {} terms but the data have only {} conditions",
                                            m.terms.size(), d.groups()));
  // Build every candidate column now, so that unusable candidates fail before any work (bad input, exit 2).
  for (const auto& c : candidates)
    if (c.is_linear()) (void)candidate_column(m, d, c);

  // Step 1: calibrate the declared model.
  const ModelForm f0 = declared_form(m, d);
  const VariantFit fit0 = fit_form(f0, d.y, all_rows(d.n()), false);
  for (std::size_t j = 0; j < m.terms.size(); ++j) R.declared_coefficients.push_back(fit0.lin.beta(static_cast<long>(j)));
  for (std::size_t j = 0; j < fit0.lin.aliased.size(); ++j)
    if (fit0.lin.aliased[j]) R.warnings.push_back(fmt::format("declared term {} is aliased on these data", R.declared_terms[j]));
  R.steps.push_back(fmt::format("1. fitted the declared model ({} terms) to {} observations at {} conditions",
                                m.terms.size(), d.n(), d.groups()));

  // Step 2: residual against replicate noise.
  R.error_before = error_summary(f0, d, fit0, Transform{});
  R.residual = R.error_before.lack_of_fit;
  R.significant = R.residual.testable && R.residual.p_value < o.alpha;
  const Eigen::VectorXd res0 = d.y - fit0.predicted;
  const Eigen::VectorXd loo0 = [&] { bool e; return loo_condition_predictions(f0, d, e); }();
  const Eigen::VectorXd mean_y = condition_means(d, d.y);
  const Eigen::VectorXd pred0 = condition_means(d, fit0.predicted), loo_pred0 = condition_means(d, loo0);
  for (int g = 0; g < d.groups(); ++g) {
    ConditionRow row;
    row.x = d.conditions.row(g).transpose();
    const auto rows = d.rows_of(g);
    row.n = static_cast<int>(rows.size());
    row.mean = mean_y(g);
    double ss = 0;
    for (int r : rows) ss += (d.y(r) - row.mean) * (d.y(r) - row.mean);
    row.sd = row.n > 1 ? std::sqrt(ss / (row.n - 1)) : kNaN;
    row.predicted_before = row.predicted_after = pred0(g);
    row.residual_before = row.residual_after = row.mean - pred0(g);
    row.loo_residual_before = row.loo_residual_after = row.mean - loo_pred0(g);
    R.per_condition.push_back(row);
  }
  R.error_after = R.error_before;
  if (!R.residual.testable) {
    R.decision = fmt::format("The residual cannot be tested ({}); nothing was added.", R.residual.message);
    R.steps.push_back("2. " + R.decision);
    return R;
  }
  R.steps.push_back(fmt::format("2. lack of fit F = {:.4g} on ({:g}, {:g}) df, p = {:.4g}: {}", R.residual.f,
                                R.residual.df_lack_of_fit, R.residual.df_pure_error, R.residual.p_value,
                                R.significant ? "the residual exceeds replicate noise" : "not significant"));
  if (!R.significant) {
    R.decision = fmt::format("The residual is within replicate noise (lack of fit p = {:.3g} >= alpha = {:g}); "
                             "nothing was added.", R.residual.p_value, o.alpha);
    for (const auto& c : candidates) {
      CandidateResult cr;
      cr.candidate = c;
      cr.status = "not evaluated: the residual is not significant";
      R.candidates.push_back(cr);
    }
    return R;
  }

  // Step 3: trace. Signatures, match with the residual, joint refit and evidence.
  const Eigen::MatrixXd grid = level_grid(d);
  std::vector<Eigen::VectorXd> sig_new(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    CandidateResult cr;
    cr.candidate = candidates[i];
    signature(m, d, candidates[i], grid, cr.signature, sig_new[i]);
    cr.signature_condition = condition_means(d, cr.signature);
    cr.match = correlation(cr.signature, res0);
    evaluate(cr, m, d, fit0, o);
    R.candidates.push_back(cr);
  }
  // Not separable: near-collinear signatures over the observations.
  for (std::size_t i = 0; i < R.candidates.size(); ++i)
    for (std::size_t j = i + 1; j < R.candidates.size(); ++j) {
      const auto& a = R.candidates[i];
      const auto& b = R.candidates[j];
      if (!a.evaluated || !b.evaluated) continue;
      const double c = correlation(a.signature, b.signature);
      if (!(std::abs(c) > o.collinear_cos)) continue;
      NotSeparable ns;
      ns.a = a.candidate.name;
      ns.b = b.candidate.name;
      ns.cos = c;
      if (is_factor_only(a.candidate) && is_factor_only(b.candidate)) {
        // Normalise each signature by its RMS over the observations and align signs; where the two differ most
        // over the grid of factor levels, one run tells them apart.
        const double na = std::sqrt(a.signature.squaredNorm() / d.n()), nb = std::sqrt(b.signature.squaredNorm() / d.n());
        const double sgn = c < 0 ? -1.0 : 1.0;
        const Eigen::VectorXd diff = sig_new[i] / na - sgn * sig_new[j] / nb;
        long best = 0;
        for (long g = 0; g < diff.size(); ++g)
          if (std::abs(diff(g)) > std::abs(diff(best))) best = g;
        ns.has_condition = std::isfinite(diff(best));
        ns.condition = grid.row(best).transpose();
        ns.separation = std::abs(diff(best));
        for (long g = 0; g < d.conditions.rows(); ++g)
          if ((d.conditions.row(g) - grid.row(best)).cwiseAbs().maxCoeff() < 1e-12) ns.condition_in_design = true;
        ns.advice = fmt::format("a run at {} ({}) separates {} from {}", point_text(d.factors, ns.condition),
                                ns.condition_in_design ? "a design point: replicate it" : "not yet in the design",
                                ns.a, ns.b);
      } else {
        ns.advice = fmt::format("vary the run order or the covariate independently of the factors to separate {} "
                                "from {}", ns.a, ns.b);
      }
      R.not_separable.push_back(ns);
    }
  // Rank: evaluated by delta BIC (ties by p value, then input order), then the rest.
  std::stable_sort(R.candidates.begin(), R.candidates.end(), [](const CandidateResult& a, const CandidateResult& b) {
    if (a.evaluated != b.evaluated) return a.evaluated;
    if (!a.evaluated) return false;
    if (a.delta_bic != b.delta_bic) return a.delta_bic < b.delta_bic - 1e-9 * std::abs(b.delta_bic);
    return a.p_value < b.p_value;
  });
  int rank = 0;
  for (auto& c : R.candidates) if (c.evaluated) c.rank = ++rank;
  R.steps.push_back(fmt::format("3. evaluated {} candidate(s); {} pair(s) not separable on these data", rank,
                                R.not_separable.size()));

  // Step 4: add the best only if its evidence holds and it predicts left-out conditions better.
  if (rank == 0) {
    R.decision = "The residual is significant but no candidate could be evaluated; nothing was added.";
    R.steps.push_back("4. " + R.decision);
    return R;
  }
  const CandidateResult& best = R.candidates.front();
  if (!(best.p_value < o.alpha) || !(best.delta_bic < 0)) {
    R.decision = fmt::format("The residual is significant but the best candidate, {}, does not explain it "
                             "(p = {:.3g}, delta BIC = {:.3g}); nothing was added: the discrepancy is unexplained "
                             "by the candidates.", best.candidate.name, best.p_value, best.delta_bic);
    R.steps.push_back("4. " + R.decision);
    return R;
  }
  if (best.candidate.kind == CandidateKind::Transform && std::isfinite(best.candidate.named_value) &&
      !best.named_value_in_ci) {
    // The family fits, but far from the transform the name states (e.g. "log" with lambda-hat = 2.9): the named
    // transform itself is not what the data show, and the trace does not swap in another one silently.
    R.decision = fmt::format("The best candidate family is {}'s, but at strength {:.4g} (95% [{:.4g}, {:.4g}]), which "
                             "excludes the named value {:g}: {} itself does not explain the residual; nothing was "
                             "added (try boxcox for a free power).", best.candidate.name, best.strength, best.ci_low,
                             best.ci_high, best.candidate.named_value, best.candidate.name);
    R.steps.push_back("4. " + R.decision);
    return R;
  }
  if (!(best.loo_rmse < R.error_before.loo_rmse)) {
    R.decision = fmt::format("{} fits better in-sample (p = {:.3g}) but does not improve the leave-one-condition-out "
                             "RMSE ({:.4g} vs {:.4g}{}); nothing was added.", best.candidate.name, best.p_value,
                             best.loo_rmse, R.error_before.loo_rmse,
                             best.loo_estimable ? "" : ": not estimable with some condition left out");
    R.steps.push_back("4. " + R.decision);
    return R;
  }
  R.added = best.candidate.name;
  R.attribution = "unique";
  for (const auto& ns : R.not_separable) {
    const std::string other = ns.a == best.candidate.name ? ns.b : ns.b == best.candidate.name ? ns.a : "";
    if (other.empty()) continue;
    for (const auto& c : R.candidates)
      if (c.candidate.name == other && c.evaluated && c.delta_bic - best.delta_bic < o.ambiguous_delta_bic) {
        R.attribution = "not_separable";
        R.alternatives.push_back(other);
      }
  }
  const ModelForm f1 = [&] {
    ModelForm f = candidate_form(m, d, best.candidate);
    if (f.transform != TransformKind::Identity) f.strength = best.strength_used;
    return f;
  }();
  Transform t1;
  const VariantFit fit1 = fit_form(f1, d.y, all_rows(d.n()), false, &t1);
  R.error_after = error_summary(f1, d, fit1, t1);
  const Eigen::VectorXd loo1 = [&] { bool e; return loo_condition_predictions(f1, d, e); }();
  const Eigen::VectorXd pred1 = condition_means(d, fit1.predicted), loo_pred1 = condition_means(d, loo1);
  for (int g = 0; g < d.groups(); ++g) {
    auto& row = R.per_condition[static_cast<std::size_t>(g)];
    row.predicted_after = pred1(g);
    row.residual_after = row.mean - pred1(g);
    row.loo_residual_after = row.mean - loo_pred1(g);
  }
  std::string alt;
  for (const auto& a : R.alternatives) alt += (alt.empty() ? "" : ", ") + a;
  R.decision = fmt::format("Added {} (strength {:.4g}, 95% [{:.4g}, {:.4g}]{}): leave-one-condition-out RMSE {:.4g} -> "
                           "{:.4g}.{}", best.candidate.name, best.strength, best.ci_low, best.ci_high,
                           best.strength_used != best.strength
                               ? fmt::format("; the model uses the named value {:g}", best.strength_used) : "",
                           R.error_before.loo_rmse, R.error_after.loo_rmse,
                           R.attribution == "not_separable"
                               ? fmt::format(" The attribution is NOT unique: {} explains these data as well (not "
                                             "separable); see not_separable for the run that would tell them apart.", alt)
                               : "");
  R.steps.push_back("4. " + R.decision);
  if (R.error_after.lack_of_fit.testable)
    R.steps.push_back(fmt::format("5. after: lack of fit p = {:.4g} ({})", R.error_after.lack_of_fit.p_value,
                                  R.error_after.lack_of_fit.p_value < o.alpha ? "still significant" : "within noise"));
  return R;
}

}  // namespace granum::trace
