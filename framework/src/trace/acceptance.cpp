// The checks one ranked candidate must pass to be added: family-corrected evidence and BIC, (named transforms) the
// named value inside its interval, no confounding with the declared terms, a better leave-one-condition-out RMSE,
// evidence that survives deleting its most influential run and any condition that stays outlying with it on. The
// loop tries the ranked candidates in order: a candidate refused here says nothing about the next one (a named
// transform whose interval misses its value is no reason to leave a real cubic term untried).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "trace/decision.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

namespace {
std::string acceptance_point(const TraceData& d, int condition) {
  std::string s;
  for (std::size_t i = 0; i < d.factors.size(); ++i)
    s += fmt::format("{}{} = {:g}", i ? ", " : "", d.factors[i], d.conditions(condition, static_cast<long>(i)));
  return s;
}
}  // namespace

Acceptance accept_candidate(const CandidateResult& best, const AcceptanceContext& x) {
  const TraceOptions& o = x.o;
  Acceptance a;
  const std::string& name = best.candidate.name;
  GateEvidence e;
  e.name = name;
  e.p_value = best.p_value;
  e.p_adjusted = best.p_holm;
  e.family = x.family.size();
  e.delta_bic = best.delta_bic;
  a.refusal = evidence_refusal(e, o.alpha);
  if (!a.refusal.empty()) return a;
  if (best.candidate.kind == CandidateKind::Transform && std::isfinite(best.candidate.named_value) &&
      !best.named_value_in_ci) {
    // The family fits, but far from the transform the name states (e.g. "log" with lambda-hat = 2.9): the named
    // transform itself is not what the data show, and the trace does not swap in another one silently.
    a.refusal = fmt::format("the {} family fits at strength {:.4g} (95% [{:.4g}, {:.4g}]), which excludes the named "
                            "value {:g}: {} itself does not explain the residual (boxcox has a free power)", name,
                            best.strength, best.ci_low, best.ci_high, best.candidate.named_value, name);
    return a;
  }
  a.confounded = is_confounded(best, o);
  if (a.confounded) e.confounded = separating_run(best, x.m, x.d).advice;
  // Candidates these data cannot tell apart are added with the attribution marked not unique (trace.cpp), so
  // the surrogate trace names no rival here.
  e.loo = o.loo_interpolated ? best.loo_rmse_interpolated : best.loo_rmse;
  e.loo_before = o.loo_interpolated ? x.loo_before_interpolated : x.loo_before;
  e.loo_estimable = best.loo_estimable;
  e.loo_scope = o.loo_interpolated ? " of the interpolated conditions" : "";
  a.refusal = attribution_refusal(e);
  if (!a.refusal.empty()) return a;
  if (o.influence_check) {
    a.influence = influence_check(best, x.m, x.d, o, x.family);
    a.steps.push_back("4a. " + a.influence.message);
    if (a.influence.checked && !a.influence.survives) {
      a.refusal = fmt::format("{} explains the residual only with observation {}{} (Cook's D = {:.3g}): without it "
                              "p = {:.3g}, delta BIC = {:.3g}; check and re-run that run", name, a.influence.observation + 1,
                              a.influence.source_row ? fmt::format(" (data row {})", a.influence.source_row) : "",
                              a.influence.cooks_distance, a.influence.p_without, a.influence.delta_bic_without);
      return a;
    }
  }
  a.form = candidate_form(x.m, x.d, best.candidate);
  if (a.form.transform != TransformKind::Identity) a.form.strength = best.strength_used;
  a.fit = fit_form(a.form, x.d.y, all_rows(x.d.n()), false, &a.transform);
  if (o.condition_outliers) {
    const std::vector<OutlyingCondition> with_candidate = outlying_conditions(a.form, a.fit, x.d, x.weights, o.alpha);
    // A condition still outlying with the candidate on is not what the candidate explains: it must keep its
    // evidence without it, or it is fitted to that one bad run.
    for (const auto& c : with_candidate) {
      a.condition_check = condition_deletion_check(best, x.m, x.d, o, x.family, c.condition);
      a.steps.push_back("4b. " + a.condition_check.message);
      if (a.condition_check.survives) continue;
      a.refused_for = c;
      a.refusal = fmt::format("{} explains the residual (p = {:.3g}) only through the condition {}, whose mean is "
                              "outlying as a whole with {} on (t = {:.3g}, Bonferroni p = {:.3g}): without it p = "
                              "{:.3g} (Holm {:.3g}). {}",
                              name, best.p_value, acceptance_point(x.d, c.condition), name, c.t, c.p_bonferroni,
                              a.condition_check.p_without, a.condition_check.p_holm_without,
                              c.runs == 1 ? "Re-run that run: it looks like a bad run, and neither runs near it nor "
                                            "an effect fitted to it would mend that"
                                          : "Its runs depart together: check what they share");
      return a;
    }
    // A condition outlying under the declared model that the candidate does explain: on a small design a real
    // effect can rest on one condition (a cubic term on its axial point), and so would a bad run there. The
    // candidate is added, and the report says which run to repeat to tell them apart.
    for (const auto& c : x.declared_outlying) {
      if (std::any_of(with_candidate.begin(), with_candidate.end(),
                      [&](const OutlyingCondition& k) { return k.condition == c.condition; }))
        continue;
      const ConditionCheck cc = condition_deletion_check(best, x.m, x.d, o, x.family, c.condition);
      a.steps.push_back("4b. " + cc.message);
      if (!a.condition_check.checked || a.condition_check.survives) a.condition_check = cc;
      // A smooth effect of the factors (a term, a transform) whose evidence rests on one outlying condition inside
      // the design's range is refused: the conditions around it constrain a smooth effect there, so an effect seen
      // only there is a bad run or a local discrepancy (a free power, or a named one, bends the response towards it
      // as readily as a term). Drift and covariates vary within conditions and are not smooth in the factors. So is
      // evidence that rests on a condition for which a better-ranked candidate was already refused as fitted to a
      // bad run. At a condition beyond the others' range (a CCD's axial point) nothing constrains an effect: a real cubic term
      // rests on it, so the candidate is added with a warning naming the run to repeat.
      const bool suspect = std::find(x.suspect_conditions.begin(), x.suspect_conditions.end(), c.condition) !=
                           x.suspect_conditions.end();
      const bool smooth = best.candidate.kind == CandidateKind::Term || best.candidate.kind == CandidateKind::Transform;
      // A condition replicated more than the typical one (a CCD's centre) holds a large share of the residual
      // degrees of freedom: deleting it says more about that loss than about where the evidence lies.
      const bool inside = smooth && x.interpolated[static_cast<std::size_t>(c.condition)] &&
                          (c.runs == 1 || c.n <= x.typical_n);
      if (!cc.survives && (suspect || inside)) {
        a.condition_check = cc;
        a.refused_for = c;
        a.refusal = fmt::format("{} explains the residual (p = {:.3g}) only through the condition {}, whose mean is "
                                "outlying as a whole under the declared model (t = {:.3g}): without it p = {:.3g} "
                                "(adjusted {:.3g}). {}", name, best.p_value, acceptance_point(x.d, c.condition), c.t,
                                cc.p_without, cc.p_holm_without,
                                suspect ? "A better-ranked candidate was already refused as fitted to a bad run there"
                                : c.runs == 1 ? "It lies inside the design, where a smooth effect cannot show at one "
                                                "condition alone: it looks like a bad run; re-run it"
                                              : "It lies inside the design, where a smooth effect cannot show at one "
                                                "condition alone; its runs depart together: check what they share");
        return a;
      }
      if (cc.survives)
        a.warnings.push_back(fmt::format(
            "the condition {} is outlying as a whole under the declared model (t = {:.3g}) and {} explains it; the "
            "evidence holds without it (p = {:.3g}, adjusted {:.3g}), but re-run it to confirm {}",
            acceptance_point(x.d, c.condition), c.t, name, cc.p_without, cc.p_holm_without, name));
      else
        a.warnings.push_back(fmt::format(
            "the evidence for {} rests on the condition {} (without it p = {:.3g}, Holm {:.3g}), which is outlying as a "
            "whole under the declared model (t = {:.3g}): a bad run there would look the same on this design; re-run "
            "it to confirm {}", name, acceptance_point(x.d, c.condition), cc.p_without, cc.p_holm_without, c.t, name));
    }
  }
  a.accepted = true;
  return a;
}

}  // namespace granum::trace::detail
