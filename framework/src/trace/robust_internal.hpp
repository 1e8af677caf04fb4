#pragma once
// Internal pieces of the robustness checks of the trace ("a trace that does not fool itself"): score
// screen, Holm, confounding, influence, outlying runs and conditions, pseudo-replication, heteroscedasticity,
// unexplained discrepancy. Each lives in its own source file; trace.cpp only sequences them.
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
                               const TraceOptions& o, int family);
std::vector<Outlier> outlying_runs(const ModelForm& f, const VariantFit& fit, const TraceData& d, double alpha);

// condition_outliers.cpp: each condition mean against the form fitted without that condition, with the pure-error
// variance (rows weighted by `weights`, or unweighted when it is empty); Bonferroni over the conditions tested.
std::vector<OutlyingCondition> outlying_conditions(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                                                   const Eigen::VectorXd& weights, double alpha);
// One sentence for the report: which runs to re-run (a condition made in one run) and which conditions depart
// with all their runs (not a bad run).
std::string outlying_summary(const TraceData& d, const std::vector<OutlyingCondition>& outlying);
// The candidate's evidence with every observation of condition `condition` deleted (criterion of the influence
// check: Bonferroni-adjusted p < alpha and delta BIC < 0).
ConditionCheck condition_deletion_check(const CandidateResult& best, const SurrogateModel& m, const TraceData& d,
                                        const TraceOptions& o, int family, int condition);
// Lack-of-fit test of the fitted form on the observations outside `conditions`.
LackOfFit lack_of_fit_without(const ModelForm& f, const VariantFit& fit, const TraceData& d,
                              const std::vector<int>& conditions);

// replication.cpp: runs = declared run ids, else observations sharing a data row (wide replicate columns).
// Returns per observation its run (0-based) or an empty vector when every observation is its own run.
std::vector<int> run_groups(const TraceData& d);
PseudoReplication check_pseudo_replication(const TraceData& d, double alpha);
TraceData run_means(const TraceData& d, const std::vector<int>& runs);

// heteroscedasticity.cpp
Heteroscedasticity check_heteroscedasticity(const TraceData& d, const SurrogateModel& m, const ModelForm& declared,
                                            const TraceOptions& o);

// discrepancy.cpp
// The outlying conditions (of the same fit) are named in the advice as runs to re-run.
Unexplained unexplained_discrepancy(const TraceData& d, const ModelForm& f, const VariantFit& fit,
                                    const std::vector<ConditionRow>& rows, bool after, int keep,
                                    const std::vector<OutlyingCondition>& outlying, double alpha);

}  // namespace granum::trace::detail
