// The trace loop: declared fit -> residual test -> candidate evidence and signatures -> separability -> add only
// with a leave-one-condition-out improvement -> errors before and after.
#include "granum/trace/trace.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/types.hpp"
#include "granum/study/distributions.hpp"
#include "trace/decision.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace {

using namespace detail;

namespace {

// |cos| of two signatures above which the candidates are one hypothesis on these data (exact aliases, up to
// rounding and the transforms' finite differences).
constexpr double kAliasCos = 1.0 - 1e-8;

bool is_factor_only(const Candidate& c) { return c.kind == CandidateKind::Term || c.kind == CandidateKind::Transform; }

// When nothing is added: a pure error above the declared noise is an effect no candidate explains.
std::string noise_sentence(const NoiseCheck& n) {
  if (!n.exceeds) return "";
  return fmt::format(" The pure error exceeds the declared noise (sd {:.4g} vs {:.4g}, p = {:.3g}): something changes "
                     "from run to run that no candidate explains; record the run order and the conditions of each run "
                     "and offer them as drift or covariate candidates.", n.sd, n.declared_sd, n.p_value);
}

// Names the conditions of the final model that are outlying as a whole (a bad run moves a condition mean, not
// its spread) with the advice to re-run them; a condition for which a candidate was refused stays named even if
// the declared model alone does not flag it, since the decision points at it.
void name_outlying_conditions(TraceResult& R, const ModelForm& f, const VariantFit& fit, const TraceData& d,
                              const TraceOptions& o, const std::optional<OutlyingCondition>& refused_for) {
  R.outlying_conditions = outlying_conditions(f, fit, d, R.heteroscedasticity.weights, o.alpha);
  if (refused_for && std::none_of(R.outlying_conditions.begin(), R.outlying_conditions.end(),
                                  [&](const OutlyingCondition& c) { return c.condition == refused_for->condition; }))
    R.outlying_conditions.push_back(*refused_for);
  if (R.outlying_conditions.empty()) return;
  for (const auto& c : R.outlying_conditions) R.warnings.push_back("outlying condition: " + c.advice);
  const std::string summary = outlying_summary(d, R.outlying_conditions);
  R.steps.push_back(fmt::format("6. condition means against the model fitted without them (Bonferroni over {} "
                                "conditions): {}", R.outlying_conditions.front().tested, summary));
  if (!refused_for) {
    std::string sentence = summary;
    sentence[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(sentence[0])));
    R.decision += " " + sentence + ".";
  }
}
}  // namespace

TraceResult run_trace(const TraceData& data, const SurrogateModel& m, const std::vector<Candidate>& candidates,
                      const TraceOptions& o) {
  TraceResult R;
  R.factors = data.factors;
  R.response = data.response;
  R.declared_terms = m.term_names();
  R.alpha = o.alpha;

  // Step 0: the independent unit. Sub-samples of one run are averaged before anything is tested.
  TraceData averaged;
  if (o.detect_pseudo_replication) {
    R.pseudo_replication = check_pseudo_replication(data, o.pseudo_alpha);
    if (R.pseudo_replication.detected) {
      averaged = run_means(data, run_groups(data));
      R.pseudo_replication.averaged = true;
      R.pseudo_replication.mixed_model = run_effect_model(m, data);
      R.warnings.push_back("pseudo-replication: " + R.pseudo_replication.message +
                           fmt::format("; the trace uses the {} run means", averaged.n()));
    }
  }
  const TraceData& d = R.pseudo_replication.averaged ? averaged : data;
  R.n = d.n();
  R.conditions = d.groups();
  if (static_cast<int>(m.terms.size()) > d.groups())
    throw std::invalid_argument(fmt::format("the declared model has {} terms but the data have only {} conditions",
                                            m.terms.size(), d.groups()));
  // Build every candidate column now, so that unusable candidates fail before any work (bad input, exit 2).
  for (const auto& c : candidates)
    if (c.is_linear()) (void)candidate_column(m, d, c);
  // Confounding of candidate columns and declared covariates with the declared terms is a property of the design
  // and the covariates, not of the residual: reported whatever the lack-of-fit gate says (a covariate that tracks a
  // factor hands its effect to that factor's coefficient and leaves no lack of fit to flag).
  R.confounded = confounded_columns(m, d, candidates, o);
  for (const auto& c : R.confounded) R.warnings.push_back("confounding: " + c.advice);

  // Step 1: calibrate the declared model.
  const ModelForm f0 = declared_form(m, d);
  const VariantFit fit0 = fit_form(f0, d.y, all_rows(d.n()), false);
  for (std::size_t j = 0; j < m.terms.size(); ++j) R.declared_coefficients.push_back(fit0.lin.beta(static_cast<long>(j)));
  for (std::size_t j = 0; j < fit0.lin.aliased.size(); ++j)
    if (fit0.lin.aliased[j]) R.warnings.push_back(fmt::format("declared term {} is aliased on these data", R.declared_terms[j]));
  // What the pictures next to the report show; computed from the declared fit, used by no decision.
  if (d.run_order)
    for (int i = 0; i < d.n(); ++i) {
      R.run_order.push_back((*d.run_order)(i));
      R.run_order_residual.push_back(d.y(i) - fit0.predicted(i));
    }
  if (o.boxcox_profile) R.boxcox_profile = boxcox_profile(f0.x, d.y);
  R.steps.push_back(fmt::format("1. fitted the declared model ({} terms) to {} observations at {} conditions{}",
                                m.terms.size(), d.n(), d.groups(),
                                R.pseudo_replication.averaged ? " (run means: pseudo-replication detected)" : ""));

  // Step 2: residual against replicate noise (weighted when the noise is heteroscedastic), and the pure error
  // against a declared noise level.
  R.error_before = error_summary(f0, d, fit0, Transform{});
  R.residual = R.error_before.lack_of_fit;
  R.heteroscedasticity = check_heteroscedasticity(d, m, f0, o);
  const LackOfFit& gate = R.heteroscedasticity.weighted ? R.heteroscedasticity.weighted_lack_of_fit : R.residual;
  R.significant = gate.testable && gate.p_value < o.alpha;
  if (R.heteroscedasticity.detected) R.warnings.push_back("heteroscedasticity: " + R.heteroscedasticity.message);
  R.noise = check_noise_level(R.residual, o.noise_sd, o.alpha, "pure error");
  R.noise_after = R.noise;
  if (R.noise.checked && (R.noise.exceeds || R.noise.below)) R.warnings.push_back("noise: " + R.noise.message);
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
  // A condition that was outlying in the model of a refused candidate (the refusal named it as a bad run).
  std::optional<OutlyingCondition> refused_for;
  // Outlying runs and conditions of the final model, and an unexplained discrepancy when the residual stays
  // significant.
  auto finish = [&](const ModelForm& f, const VariantFit& fit, bool after) {
    R.outliers = outlying_runs(f, fit, d, o.alpha);
    for (const auto& out : R.outliers) R.warnings.push_back("outlier: " + out.advice);
    if (o.condition_outliers) name_outlying_conditions(R, f, fit, d, o, refused_for);
    const bool stays = after ? R.error_after.lack_of_fit.testable && R.error_after.lack_of_fit.p_value < o.alpha
                             : R.significant;
    if (stays) {
      R.unexplained = unexplained_discrepancy(d, f, fit, R.per_condition, after, o.discrepancy_conditions,
                                              R.outlying_conditions, o.alpha);
      R.steps.push_back("7. " + R.unexplained.advice);
    }
    return R;
  };
  if (!gate.testable) {
    R.decision = fmt::format("The residual cannot be tested ({}); nothing was added.", R.residual.message);
    R.steps.push_back("2. " + R.decision);
    return finish(f0, fit0, false);
  }
  R.steps.push_back(fmt::format("2. lack of fit F = {:.4g} on ({:g}, {:g}) df, p = {:.4g}{}: {}", gate.f,
                                gate.df_lack_of_fit, gate.df_pure_error, gate.p_value,
                                R.heteroscedasticity.weighted ? " (weighted: heteroscedastic noise)" : "",
                                R.significant ? "the residual exceeds replicate noise" : "not significant"));
  if (R.noise.checked) R.steps.push_back("2a. " + R.noise.message);
  // The candidates' own tests, corrected for the family, decide; the lack-of-fit test is one more screen, not a
  // gate. Under heteroscedastic noise the candidates' unweighted tests are not valid, so the weighted lack-of-fit
  // test stays a gate there.
  const bool gated = o.lack_of_fit_gate || R.heteroscedasticity.weighted;
  if (!R.significant && gated) {
    R.decision = R.heteroscedasticity.weighted
                     ? fmt::format("The replicate noise is heteroscedastic (Brown-Forsythe p = {:.3g}); weighted by it, "
                                   "the residual is within noise (lack of fit p = {:.3g}, unweighted {:.3g}): the spread "
                                   "is noise, not a missing mean effect; the mean model was left alone.",
                                   R.heteroscedasticity.p_value, gate.p_value, R.residual.p_value)
                     : fmt::format("The residual is within replicate noise (lack of fit p = {:.3g} >= alpha = {:g}); "
                                   "nothing was added.", gate.p_value, o.alpha);
    R.decision += noise_sentence(R.noise);
    for (const auto& c : candidates) {
      CandidateResult cr;
      cr.candidate = c;
      cr.status = "not evaluated: the residual is not significant";
      R.candidates.push_back(cr);
    }
    return finish(f0, fit0, false);
  }

  // Step 3a: screen every candidate by its score test from the declared fit (cheap).
  const Eigen::MatrixXd grid = level_grid(d);
  std::vector<Eigen::VectorXd> sig_new(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    CandidateResult cr;
    cr.candidate = candidates[i];
    score_test(cr, m, d, fit0);
    R.candidates.push_back(cr);
  }
  // Step 3b: confirm the strongest by a joint refit (declared coefficients + strength); signatures of all, since
  // they say which candidates are aliases of one another.
  std::vector<std::size_t> by_score(R.candidates.size());
  for (std::size_t i = 0; i < by_score.size(); ++i) by_score[i] = i;
  std::stable_sort(by_score.begin(), by_score.end(), [&](std::size_t a, std::size_t b) {
    const auto &x = R.candidates[a], &y = R.candidates[b];
    if (x.screened != y.screened) return x.screened;
    return x.score_statistic > y.score_statistic;
  });
  std::vector<bool> screened_out(R.candidates.size(), false);
  for (std::size_t k = 0; k < by_score.size(); ++k) {
    CandidateResult& cr = R.candidates[by_score[k]];
    signature(m, d, cr.candidate, grid, cr.signature, sig_new[by_score[k]]);
    cr.signature_condition = condition_means(d, cr.signature);
    cr.match = correlation(cr.signature, res0);
    // Not screened: aliased with the declared model (zero signature) or a transform not defined here; the refit
    // says which.
    if (cr.screened && o.confirm_max > 0 && static_cast<int>(k) >= o.confirm_max) {
      screened_out[by_score[k]] = true;
      continue;
    }
    evaluate(cr, m, d, fit0, o);
    collinearity(cr, m, d);
    if (cr.evaluated) ++R.refitted;
  }
  // The family: alias groups of the screened and the confirmed candidates, corrected by the step-down min-p over
  // the groups (family.cpp), for the score p values and for the confirming ones (joint-refit p; score p for those
  // not refitted).
  const auto groups = group_aliases(R.candidates, kAliasCos);
  R.family = static_cast<int>(groups.size());
  std::vector<Eigen::VectorXd> representatives;
  std::vector<std::vector<double>> named_offsets;  // per group and member: a named transform's distance, else NaN
  for (const auto& g : groups) {
    representatives.push_back(R.candidates[g.front()].signature);
    std::vector<double> offsets;
    for (std::size_t i : g) {
      const CandidateResult& c = R.candidates[i];
      const bool named = c.evaluated && c.candidate.kind == CandidateKind::Transform &&
                         std::isfinite(c.candidate.named_value) && c.score_information > 0;
      offsets.push_back(named ? std::abs(c.candidate.named_value - c.candidate.off_value()) *
                                    std::sqrt(c.score_information)
                              : kNaN);
    }
    named_offsets.push_back(offsets);
  }
  // Confirming p values: a named transform's is for its named value; score p values are all two-sided.
  Family score_family;  // all two-sided: for the score p values
  const Family family(representatives, named_offsets, 20000, &score_family);
  for (const auto& g : groups) {
    std::vector<std::string> names;
    for (std::size_t i : g) names.push_back(R.candidates[i].candidate.name);
    R.alias_groups.push_back(names);
  }
  {
    std::vector<double> score_p, confirm_p;
    for (const auto& c : R.candidates) {
      score_p.push_back(c.score_p);
      confirm_p.push_back(c.evaluated ? c.p_value : c.score_p);
    }
    const auto score_adj = adjust_over_groups(score_family, groups, score_p);
    const auto confirm_adj = adjust_over_groups(family, groups, confirm_p);
    for (std::size_t i = 0; i < R.candidates.size(); ++i) {
      auto& c = R.candidates[i];
      if (c.alias_group < 0) continue;
      c.score_p_holm = score_adj[i];
      c.p_holm = confirm_adj[i];
      if (screened_out[i])
        c.status = fmt::format("screened out: score test only (Holm p = {:.3g}); not among the {} strongest",
                               c.score_p_holm, o.confirm_max);
    }
    R.screened = 0;
    for (const auto& c : R.candidates) R.screened += c.alias_group >= 0;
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
  R.steps.push_back(fmt::format("3. screened {} candidate(s) by score tests ({} hypotheses once aliases are grouped, "
                                "step-down min-p), confirmed {} by joint refits; {} pair(s) not separable, {} confounded with the "
                                "declared terms", R.screened, R.family, rank, R.not_separable.size(),
                                R.confounded.size()));

  // Step 4: try the ranked candidates in order; the first that passes every check (acceptance.cpp) is added.
  const std::string residual_text =
      R.significant ? "The residual is significant"
                    : fmt::format("The lack of fit is within replicate noise (p = {:.3g})", gate.p_value);
  auto stop = [&](std::string why) {
    R.decision = std::move(why) + noise_sentence(R.noise);
    R.steps.push_back("4. " + R.decision);
    return finish(f0, fit0, false);
  };
  if (rank == 0) return stop(nothing_added(residual_text, {}));
  const std::vector<OutlyingCondition> declared_outlying =
      o.condition_outliers ? outlying_conditions(f0, fit0, d, R.heteroscedasticity.weights, o.alpha)
                           : std::vector<OutlyingCondition>{};
  std::vector<int> suspects;  // conditions a refused candidate was fitted to (a bad run there)
  const std::vector<bool> interpolated = interpolated_conditions(d);
  const int typical_n = [&] {
    std::vector<int> n;
    for (int g = 0; g < d.groups(); ++g) n.push_back(static_cast<int>(d.rows_of(g).size()));
    std::nth_element(n.begin(), n.begin() + static_cast<long>(n.size() / 2), n.end());
    return n[n.size() / 2];
  }();
  const AcceptanceContext context{m, d, o, family, R.error_before.loo_rmse, rmse_over(d, d.y - loo0, interpolated),
                                  R.heteroscedasticity.weights, declared_outlying, suspects, interpolated, typical_n};
  // The ranked candidates are the evaluated ones, in front (the sort above).
  std::optional<Acceptance> chosen;
  int refused = 0;
  const Decision decision = first_accepted(static_cast<std::size_t>(rank), [&](std::size_t i) {
    CandidateResult& c = R.candidates[i];
    Acceptance acc = accept_candidate(c, context);
    c.tried = true;
    for (const auto& step : acc.steps) R.steps.push_back(step);
    if (acc.accepted) {
      chosen = std::move(acc);
      return std::string();
    }
    c.refusal = acc.refusal;
    if (acc.refused_for) suspects.push_back(acc.refused_for->condition);
    if (refused++ == 0) {
      // The best-ranked candidate's checks and refusal are the ones the report shows when nothing is added.
      R.influence = acc.influence;
      R.condition_check = acc.condition_check;
      refused_for = acc.refused_for;
      if (acc.confounded) R.attribution = "confounded";
    }
    return acc.refusal.empty() ? std::string("refused") : acc.refusal;  // every refusal says why; never ""
  });
  if (!decision.chosen) return stop(nothing_added(residual_text, decision));
  const std::size_t chosen_index = *decision.chosen;
  const CandidateResult& best = R.candidates[chosen_index];
  R.influence = chosen->influence;
  R.condition_check = chosen->condition_check;
  refused_for.reset();
  for (const auto& w : chosen->warnings) R.warnings.push_back(w);
  const ModelForm& f1 = chosen->form;
  const VariantFit& fit1 = chosen->fit;
  const Transform& t1 = chosen->transform;
  R.added = best.candidate.name;
  R.attribution = "unique";
  for (const auto& a : best.aliases) {
    // An alias is the same column on this design: the data cannot say which of the two it is.
    if (std::find(R.alternatives.begin(), R.alternatives.end(), a) == R.alternatives.end()) R.alternatives.push_back(a);
    R.attribution = "not_separable";
  }
  for (const auto& ns : R.not_separable) {
    const std::string other = ns.a == best.candidate.name ? ns.b : ns.b == best.candidate.name ? ns.a : "";
    if (other.empty()) continue;
    for (const auto& c : R.candidates)
      if (c.candidate.name == other && c.evaluated && c.delta_bic - best.delta_bic < o.ambiguous_delta_bic) {
        R.attribution = "not_separable";
        if (std::find(R.alternatives.begin(), R.alternatives.end(), other) == R.alternatives.end())
          R.alternatives.push_back(other);
      }
  }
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
  R.decision = fmt::format("Added {} (strength {:.4g}, 95% [{:.4g}, {:.4g}]{}; Holm-adjusted p = {:.3g}): "
                           "leave-one-condition-out RMSE {:.4g} -> {:.4g}.{}", best.candidate.name, best.strength,
                           best.ci_low, best.ci_high,
                           best.strength_used != best.strength
                               ? fmt::format("; the model uses the named value {:g}", best.strength_used) : "",
                           best.p_holm, R.error_before.loo_rmse, R.error_after.loo_rmse,
                           R.attribution == "not_separable"
                               ? fmt::format(" The attribution is NOT unique: {} explains these data as well (not "
                                             "separable); see not_separable for the run that would tell them apart.", alt)
                               : "");
  if (!R.significant && R.residual.testable)
    R.decision += fmt::format(" The lack-of-fit test alone did not flag the residual (p = {:.3g}): {}.", R.residual.p_value,
                              is_factor_only(best.candidate)
                                  ? "the candidate's own 1-df test is sharper than the omnibus test"
                                  : "the effect changes between the replicates of a condition and so hides in the pure error");
  R.steps.push_back("4. " + R.decision);
  if (!is_factor_only(best.candidate)) {
    // Drift or a covariate explains part of the spread within conditions: the pure error of the final model is
    // what is left of it.
    R.noise_after = check_noise_level(R.error_after.lack_of_fit, o.noise_sd, o.alpha,
                                      "pure error with " + best.candidate.name);
    if (R.noise_after.checked) R.steps.push_back("5a. " + R.noise_after.message);
  }
  if (R.error_after.lack_of_fit.testable)
    R.steps.push_back(fmt::format("5. after: lack of fit p = {:.4g} ({})", R.error_after.lack_of_fit.p_value,
                                  R.error_after.lack_of_fit.p_value < o.alpha ? "still significant" : "within noise"));
  return finish(f1, fit1, true);
}

}  // namespace granum::trace
