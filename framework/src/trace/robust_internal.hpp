#pragma once
// Internal pieces of the robustness checks of the trace ("a trace that does not fool itself"): score
// screen, Holm, confounding, influence, outlying runs and conditions, pseudo-replication, heteroscedasticity,
// unexplained discrepancy. Each lives in its own source file; trace.cpp only sequences them.
#include <optional>
#include <string>
#include <vector>

#include "trace/trace_internal.hpp"

namespace granum::trace::detail {

// evidence.cpp: joint refit (declared coefficients + strength), nested F or LR test, AIC/BIC, LOO RMSE.
void evaluate(CandidateResult& r, const SurrogateModel& m, const TraceData& d, const VariantFit& declared,
              const TraceOptions& o);

// screen.cpp: score (Lagrange-multiplier) test of the strength at its off value from the declared fit alone.
void score_test(CandidateResult& r, const SurrogateModel& m, const TraceData& d, const VariantFit& declared);
// Holm step-down adjusted p values (same order as p).
std::vector<double> holm_adjust(const std::vector<double>& p);

// family.cpp: groups of screened candidates whose signatures have |cos| > alias_cos (sets alias_group and aliases).
std::vector<std::vector<std::size_t>> group_aliases(std::vector<CandidateResult>& c, double alias_cos);
// The null distribution of the members' p values (one signature per alias group), simulated with a fixed seed.
// named_offsets[g]: per member of group g, a named transform's distance from its off value in standard errors
// along its signature (its statistic is one-sided), NaN for a two-sided member; empty: all two-sided.
// The scores are z = L xi (L L' the members' cosines, xi standard normal draws from a fixed seed, drawn once per
// process and family size). `two_sided`, when given, is set to the family of the same draws with every member
// two-sided (named_offsets empty): both from one pass over the draws.
class Family {
 public:
  Family() = default;
  Family(const std::vector<Eigen::VectorXd>& signatures, const std::vector<std::vector<double>>& named_offsets,
         int draws = 20000, Family* two_sided = nullptr);
  int size() const { return static_cast<int>(p_.cols()); }
  // p adjusted against the whole family: P(min over all members p <= p) (the first step of the step-down).
  double first_step(double p) const;
  // Step-down min-p adjusted p values of the members (in the order of p).
  std::vector<double> step_down(const std::vector<double>& p) const;

 private:
  // P(min over `members` p <= p); Bonferroni where fewer than kMinCount draws fall at or below p.
  double tail(double p, const std::vector<long>& members) const;
  static constexpr long kMinCount = 20;
  Eigen::MatrixXd p_;  // draws x members
};
// Per candidate (in the order of p): the step-down adjusted p of its group (a group's p is its smallest member p).
std::vector<double> adjust_over_groups(const Family& family, const std::vector<std::vector<std::size_t>>& groups,
                                       const std::vector<double>& p);

// noise_level.cpp: the pure error of `pure_error` against a declared noise sd (`what` names it in the message).
NoiseCheck check_noise_level(const LackOfFit& pure_error, double declared_sd, double alpha, const std::string& what);

// confounding.cpp: VIF and largest |cos| with a declared term (linear candidates; NaN for transforms).
void collinearity(CandidateResult& r, const SurrogateModel& m, const TraceData& d);
bool is_confounded(const CandidateResult& r, const TraceOptions& o);
// Every linear candidate and every declared covariate column that is confounded with the declared terms, with its
// separating run: reported before the lack-of-fit gate, since a confounded column's effect hides in the declared
// coefficients whether or not a residual is left.
std::vector<Confounding> confounded_columns(const SurrogateModel& m, const TraceData& d,
                                            const std::vector<Candidate>& candidates, const TraceOptions& o);
// The one run (grid of factor levels, and for drift/covariates an extreme column value) that most reduces the
// variance of the candidate's strength in the joint model.
Confounding separating_run(const CandidateResult& r, const SurrogateModel& m, const TraceData& d);

// influence.cpp
InfluenceCheck influence_check(const CandidateResult& best, const SurrogateModel& m, const TraceData& d,
                               const TraceOptions& o, const Family& family);
std::vector<Outlier> outlying_runs(const ModelForm& f, const VariantFit& fit, const TraceData& d, double alpha);

// condition_outliers.cpp: each condition mean against the form fitted without that condition, with the pure-error
// variance (rows weighted by `weights`, or unweighted when it is empty); Bonferroni over the conditions tested.
std::vector<OutlyingCondition> outlying_conditions(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                                                   const Eigen::VectorXd& weights, double alpha);
// One sentence for the report: which runs to re-run (a condition made in one run) and which conditions depart
// with all their runs (not a bad run).
std::string outlying_summary(const TraceData& d, const std::vector<OutlyingCondition>& outlying);
// The candidate's evidence with every observation of condition `condition` deleted (criterion of the influence
// check: p adjusted against the whole family < alpha and delta BIC < 0).
ConditionCheck condition_deletion_check(const CandidateResult& best, const SurrogateModel& m, const TraceData& d,
                                        const TraceOptions& o, const Family& family, int condition);
// Lack-of-fit test of the fitted form on the observations outside `conditions`.
LackOfFit lack_of_fit_without(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                              const std::vector<int>& conditions);

// replication.cpp: runs = declared run ids, else observations sharing a data row (wide replicate columns).
// Returns per observation its run (0-based) or an empty vector when every observation is its own run.
std::vector<int> run_groups(const TraceData& d);
PseudoReplication check_pseudo_replication(const TraceData& d, double alpha);
TraceData run_means(const TraceData& d, const std::vector<int>& runs);
// The declared model with a random run intercept, fitted by REML on every observation (runs as run_groups).
study::MixedModelFit run_effect_model(const SurrogateModel& m, const TraceData& d);

// heteroscedasticity.cpp
Heteroscedasticity check_heteroscedasticity(const TraceData& d, const SurrogateModel& m, const ModelForm& declared,
                                            const TraceOptions& o);

// acceptance.cpp: the checks a ranked candidate must pass to be added (the loop tries them in rank order).
struct AcceptanceContext {
  const SurrogateModel& m;
  const TraceData& d;
  const TraceOptions& o;
  const Family& family;                         // the multiplicity family (alias groups)
  double loo_before;                            // leave-one-condition-out RMSE of the declared model
  double loo_before_interpolated;               // the same over the interpolated conditions
  const Eigen::VectorXd& weights;               // heteroscedastic weights (empty: none)
  const std::vector<OutlyingCondition>& declared_outlying;  // outlying conditions of the declared model
  // Conditions for which an earlier-ranked candidate was refused as resting on a bad run there.
  const std::vector<int>& suspect_conditions;
  const std::vector<bool>& interpolated;        // per condition: predicting it from the others is an interpolation
  int typical_n;                                // median observations per condition
};
struct Acceptance {
  bool accepted = false;
  bool confounded = false;                      // refused as confounded with the declared terms
  std::string refusal;                          // why not (a clause: "A3 does not ...")
  InfluenceCheck influence;
  ConditionCheck condition_check;
  std::optional<OutlyingCondition> refused_for;  // the outlying condition it was refused for
  std::vector<std::string> steps, warnings;
  ModelForm form;                               // the model with the candidate on (when the checks got that far)
  VariantFit fit;
  Transform transform;
};
Acceptance accept_candidate(const CandidateResult& c, const AcceptanceContext& context);

// discrepancy.cpp
// The outlying conditions (of the same fit) are named in the advice as runs to re-run.
Unexplained unexplained_discrepancy(const TraceData& d, const ModelForm& f, const VariantFit& fit,
                                    const std::vector<ConditionRow>& rows, bool after, int keep,
                                    const std::vector<OutlyingCondition>& outlying, double alpha);

}  // namespace granum::trace::detail
