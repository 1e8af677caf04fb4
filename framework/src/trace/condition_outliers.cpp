// Outlying conditions. A run that went wrong as a whole (a wrong setting, a bad batch: every replicate of it
// shifted together) leaves the spread within its condition alone and moves the condition mean. The
// observation-level test cannot see it: the fit follows the shifted mean part of the way and each observation's
// own residual stays small. So each condition mean is tested against the model fitted without that condition:
// the deletion residual r_c = ybar_c - xbar_c' b_(-c) has variance sigma^2 (1/n_c + xbar_c' (X'X)^-1_(-c) xbar_c)
// and, under the model, is independent of the pure error (the spread within conditions), so
// t_c = r_c / (s_PE sqrt(1/n_c + ...)) follows t on the pure-error df exactly; Bonferroni over the conditions
// tested keeps the family-wise false-alarm rate at alpha. One bad run also spoils the deletion residuals of the
// other conditions (their folds still contain it: with 9 conditions and 6 terms the swamping is strong), so the
// test is sequential: the most outlying condition is flagged if it exceeds the threshold, set aside, and the rest
// are tested again without it, until none exceeds. Under the model the first step is the only one that can raise
// a false alarm, so the family-wise rate stays at alpha. With heteroscedastic noise the rows are weighted by the
// gate's weights 1/sigma^2(x) (then 1/n_c becomes 1/sum of the condition's weights).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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
// the scaled rows outside that condition and the conditions set aside; false when the model is not estimable
// without them (untestable there).
bool deletion_residual(const ModelForm& f, const Eigen::MatrixXd& xs, const Eigen::VectorXd& zs,
                       const Eigen::VectorXd& z, const Eigen::VectorXd& w, const TraceData& d, int condition,
                       const std::vector<bool>& set_aside, int full_rank, double& residual, double& variance_factor) {
  std::vector<int> train;
  for (int i = 0; i < d.n(); ++i) {
    const int g = d.condition[static_cast<std::size_t>(i)];
    if (g != condition && !set_aside[static_cast<std::size_t>(g)]) train.push_back(i);
  }
  const LinearFit fit = fit_linear_rows(xs, zs, train);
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

// Independent runs per condition: declared run ids or shared data rows, else every observation is its own run.
std::vector<int> runs_per_condition(const TraceData& d) {
  const std::vector<int> run = run_groups(d);
  std::vector<std::vector<int>> seen(static_cast<std::size_t>(d.groups()));
  for (int i = 0; i < d.n(); ++i) {
    auto& s = seen[static_cast<std::size_t>(d.condition[static_cast<std::size_t>(i)])];
    const int r = run.empty() ? i : run[static_cast<std::size_t>(i)];
    if (std::find(s.begin(), s.end(), r) == s.end()) s.push_back(r);
  }
  std::vector<int> count;
  for (const auto& s : seen) count.push_back(static_cast<int>(s.size()));
  return count;
}

// One run at the condition: a bad run, re-run it. Several runs that all depart together are not one bad run:
// they share a fault, or the model lacks an effect there.
std::string outlying_advice(const TraceData& d, const OutlyingCondition& c) {
  const std::string test = fmt::format("its mean departs from the model fitted without it by {:.4g} (t = {:.3g} on "
                                       "{:g} df > {:.3g}, Bonferroni p = {:.3g} over {} conditions)", c.residual, c.t,
                                       c.df, c.threshold, c.p_bonferroni, c.tested);
  if (c.runs == 1)
    return fmt::format("the run at {} ({} observation{}) is outlying as a whole: {}, while its own spread is ordinary: "
                       "check how that run was made and re-run it (more runs near it, or an effect fitted to it, "
                       "would not mend a bad run)", condition_text(d, c.condition), c.n, c.n == 1 ? "" : "s", test);
  return fmt::format("the {} runs at {} depart together: {}; that is not one bad run: check what those runs share, "
                     "else the model lacks an effect there", c.runs, condition_text(d, c.condition), test);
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
  const std::vector<int> runs = runs_per_condition(d);
  std::vector<bool> set_aside(static_cast<std::size_t>(d.groups()), false);
  // The family is fixed by the first step (every condition testable on all the data): the threshold of the later
  // steps is the same, so they are no easier than the first.
  int family = 0;
  double threshold = 0;
  for (;;) {
    std::vector<OutlyingCondition> step;
    for (int g = 0; g < d.groups(); ++g) {
      if (set_aside[static_cast<std::size_t>(g)]) continue;
      OutlyingCondition c;
      double v = 0;
      if (!deletion_residual(f, xs, zs, z, w, d, g, set_aside, full_rank, c.residual, v)) continue;
      c.condition = g;
      c.n = static_cast<int>(d.rows_of(g).size());
      c.runs = runs[static_cast<std::size_t>(g)];
      c.sd = std::sqrt(s2 * v);
      c.t = c.residual / c.sd;
      c.df = pe.df();
      step.push_back(c);
    }
    if (step.empty()) break;
    if (family == 0) {
      family = static_cast<int>(step.size());
      threshold = study::t_critical_two_sided(alpha / family, pe.df());
    }
    auto worst = std::max_element(step.begin(), step.end(), [](const OutlyingCondition& a, const OutlyingCondition& b) {
      return std::abs(a.t) < std::abs(b.t);
    });
    if (!(std::abs(worst->t) > threshold)) break;
    worst->threshold = threshold;
    worst->tested = family;
    worst->p_bonferroni = std::min(1.0, family * study::t_pvalue_two_sided(worst->t, worst->df));
    worst->advice = outlying_advice(d, *worst);
    set_aside[static_cast<std::size_t>(worst->condition)] = true;
    out.push_back(*worst);
  }
  return out;
}

std::string outlying_summary(const TraceData& d, const std::vector<OutlyingCondition>& outlying) {
  std::string single, shared;
  int n_single = 0, n_shared = 0;
  for (const auto& c : outlying) {
    const std::string item = fmt::format("{} (t = {:.3g})", condition_text(d, c.condition), c.t);
    if (c.runs == 1) {
      single += (n_single++ ? "; " : "") + item;
    } else {
      shared += fmt::format("{}{} runs at {}", n_shared++ ? "; " : "", c.runs, item);
    }
  }
  std::string s;
  if (n_single > 0)
    s = fmt::format("the run{} at {} {} outlying as a whole: re-run {} (a bad run is not mended by runs near it or "
                    "by an effect fitted to it)", n_single == 1 ? "" : "s", single, n_single == 1 ? "is" : "are",
                    n_single == 1 ? "it" : "them");
  if (n_shared > 0)
    s += fmt::format("{}the {} depart together: not one bad run; check what they share, else the model lacks an "
                     "effect there", s.empty() ? "" : "; ", shared);
  return s;
}

ConditionCheck condition_deletion_check(const CandidateResult& best, const SurrogateModel& m, const TraceData& d,
                                        const TraceOptions& o, const Family& family, int condition) {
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
  cc.p_holm_without = family.first_step(cc.p_without);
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
