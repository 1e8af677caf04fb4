#pragma once
// The decision both traces make, surrogate and simulation-backed: the candidates in rank order, each through the
// same gates (evidence after the family correction with a lower BIC; not confounded with the declared model; not
// one of two candidates the data cannot tell apart; a lower leave-one-condition-out error), then the back end's own
// checks; the first that passes everything is added. A refusal says nothing about the next candidate.
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace granum::trace::detail {

// What a candidate brings to the common gates.
struct GateEvidence {
  std::string name;
  double p_value = NAN;
  double p_adjusted = NAN;   // corrected over the family of hypotheses
  std::size_t family = 1;    // hypotheses in that family
  double delta_bic = NAN;    // with the candidate minus without it
  std::string confounded;    // non-empty: confounded with the declared model, and what would separate them
  std::string rival;         // non-empty: an eligible candidate these data cannot tell apart from it, and the advice
  double loo = NAN, loo_before = NAN;  // leave-one-condition-out error with and without it (NaN: not estimable)
  bool loo_estimable = true;           // false: some condition left out leaves a column without data
  std::string loo_scope;     // what the LOO error is over when not every condition (" of the interpolated conditions")
};

// The evidence gate's rule: significant after the family correction, and a lower BIC.
inline bool has_evidence(double p_adjusted, double delta_bic, double alpha) {
  return p_adjusted < alpha && delta_bic < 0;
}
// Gate 1: the evidence. "" when has_evidence holds.
std::string evidence_refusal(const GateEvidence& e, double alpha);
// Gates 2-4, for a candidate with evidence: confounding, a rival it cannot be told apart from, the
// leave-one-condition-out error. "" when it passes them.
std::string attribution_refusal(const GateEvidence& e);

// The loop: `check(i)` is the refusal of the i-th candidate in rank order ("" = accepted). Stops at the first
// accepted one.
struct Decision {
  std::optional<std::size_t> chosen;  // in rank order
  std::vector<std::string> refusals;  // of the candidates tried before it (all of them when none is chosen)
};
Decision first_accepted(std::size_t candidates, const std::function<std::string(std::size_t)>& check);

// "..., but no candidate passes every check: REFUSAL. Nothing was added. The other N were tried ... too."
std::string nothing_added(const std::string& residual_text, const Decision& d);

}  // namespace granum::trace::detail
