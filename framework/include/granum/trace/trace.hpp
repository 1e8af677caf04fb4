#pragma once
// The trace loop at the surrogate level (issue 6): fit the declared model, test its residual against replicate
// noise, trace the residual to candidate effects, add the best one only if it improves leave-one-condition-out
// error, and report the error before and after. Every step's numbers are kept in TraceResult so that the JSON,
// Markdown and SVG writers (trace_report.hpp) only format.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/trace/candidate.hpp"
#include "granum/trace/dataset.hpp"

namespace granum::trace {

struct TraceOptions {
  double alpha = 0.05;                 // level of the lack-of-fit test and of a candidate's test
  double collinear_cos = 0.95;         // |cos| of two signatures above which the candidates are not separable
  double ambiguous_delta_bic = 2.0;    // a not-separable rival within this much BIC makes the attribution ambiguous
  double level = 0.95;                 // of strength intervals
};

// Lack-of-fit F test of a fit against pure error: the saturated model (one mean per condition, plus the same
// non-factor columns) gives pure error; lack of fit is the rest of the residual.
struct LackOfFit {
  bool testable = false;               // needs replicated conditions (df pure error > 0) and df lack of fit > 0
  double ss_lack_of_fit = 0, ss_pure_error = 0;
  double df_lack_of_fit = 0, df_pure_error = 0;
  double f = 0, p_value = 0;
  std::string message;                 // why not testable
};

struct ErrorSummary {
  // All in the response's units on its original scale (transformed fits are back-transformed).
  double rmse = 0;           // in-sample, sqrt(mean over observations of (y - yhat)^2)
  double loo_rmse = 0;       // leave one condition out: all its observations out, refit, predict them
  double max_abs = 0;        // max over conditions of |mean measured - mean predicted|
  double loo_max_abs = 0;    // the same with the leave-one-condition-out predictions
  bool loo_estimable = true; // false when leaving some condition out makes the model not estimable
  double pure_error_sd = 0;  // sqrt(SS_PE / df_PE) of the data (original scale)
  double pure_error_relative = 0;  // rmse / pure_error_sd
  double press = 0;          // sum of squared leave-one-observation-out errors (hat-matrix formula, strength fixed)
  double pred_r2 = 0;        // 1 - PRESS / SS_total
  double r2 = 0;             // 1 - SSE / SS_total (original scale)
  LackOfFit lack_of_fit;     // of this fit (on its fitting scale)
};

struct CandidateResult {
  Candidate candidate;
  std::string status = "ok";           // "ok", or why it was not evaluated ("aliased with the declared model", ...)
  bool evaluated = false;
  int rank = 0;                        // 1 = best evidence; 0 when not evaluated
  Eigen::VectorXd signature;           // per observation: d(prediction)/d(strength) at off, declared refitted
  Eigen::VectorXd signature_condition; // per condition (mean over its observations)
  double match = 0;                    // correlation of signature and declared residual over the observations
  double strength = 0, strength_se = 0;  // estimate from the joint refit (profile for transforms)
  double strength_used = 0;            // in the model that would be added: the estimate, or for a named transform
                                       // (tan_deg, log, sqrt) its named value (the hypothesis the name states)
  double ci_low = 0, ci_high = 0;
  std::string ci_method;               // "t" (linear candidates) or "profile" (transforms)
  bool ci_low_open = false, ci_high_open = false;
  bool named_value_in_ci = false;      // transforms: does the interval contain the value the name stands for
  double delta_bic = 0, delta_aic = 0; // (declared + candidate) minus declared: negative favours the candidate
  std::string test;                    // "F" (nested F test) or "LR" (likelihood ratio, chi2 with 1 df)
  double statistic = 0, p_value = 1;
  double df1 = 1, df2 = 0;             // of the F test
  double loo_rmse = 0;                 // leave-one-condition-out RMSE with this candidate on
  bool loo_estimable = true;
};

struct NotSeparable {
  std::string a, b;
  double cos = 0;                      // of their signatures over the observations
  bool has_condition = false;          // a separating condition could be computed (factor-only candidates)
  Eigen::VectorXd condition;           // actual factor values where their normalised signatures differ most
  bool condition_in_design = false;    // that point is already a design point
  double separation = 0;               // the difference there (normalised signatures, units of their RMS)
  std::string advice;
};

struct ConditionRow {
  Eigen::VectorXd x;                   // actual factor values
  int n = 0;
  double mean = 0, sd = 0;             // sd NaN when n = 1
  double predicted_before = 0, residual_before = 0, loo_residual_before = 0;
  double predicted_after = 0, residual_after = 0, loo_residual_after = 0;
};

struct TraceResult {
  std::vector<std::string> factors;
  std::string response;
  std::vector<std::string> declared_terms;
  std::vector<double> declared_coefficients;  // coded units
  int n = 0, conditions = 0;
  double alpha = 0.05;

  LackOfFit residual;                  // step 2: declared model against pure error
  bool significant = false;
  std::vector<CandidateResult> candidates;  // in ranking order (evaluated first), then not evaluated
  std::vector<NotSeparable> not_separable;

  std::optional<std::string> added;    // name of the added candidate
  std::string attribution = "none";    // "unique", "not_separable" (a rival explains the residual as well), "none"
  std::vector<std::string> alternatives;  // rivals that make the attribution ambiguous
  std::string decision;                // one sentence: why something was or was not added

  ErrorSummary error_before, error_after;  // error_after == error_before when nothing was added
  std::vector<ConditionRow> per_condition;
  std::vector<std::string> steps;      // human-readable log of the loop
  std::vector<std::string> warnings;
};

// Runs the loop. Throws std::invalid_argument when a candidate cannot be built on these data (e.g. drift without
// run order, a term already declared) or when the declared model has more parameters than conditions.
TraceResult run_trace(const TraceData& data, const SurrogateModel& model, const std::vector<Candidate>& candidates,
                      const TraceOptions& options = {});

// Lack of fit of a least-squares fit of z on x against pure error over the conditions of `data`.
// `extra` columns (not functions of the factors) are added to the saturated model as well.
LackOfFit lack_of_fit(const TraceData& data, const Eigen::MatrixXd& x, const Eigen::VectorXd& z,
                      const Eigen::MatrixXd& extra = {});

}  // namespace granum::trace
