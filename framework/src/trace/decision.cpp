// The gates and the loop of the decision both traces make (decision.hpp).
#include "trace/decision.hpp"

#include <fmt/format.h>

namespace granum::trace::detail {

std::string evidence_refusal(const GateEvidence& e, double alpha) {
  if (has_evidence(e.p_adjusted, e.delta_bic, alpha)) return "";
  return fmt::format("{} does not explain the residual (p = {:.3g}, adjusted over {} {} {:.3g}, delta BIC = {:.3g})",
                     e.name, e.p_value, e.family, e.family == 1 ? "hypothesis" : "hypotheses", e.p_adjusted,
                     e.delta_bic);
}

std::string attribution_refusal(const GateEvidence& e) {
  if (!e.confounded.empty())
    return fmt::format("{} explains the residual (p = {:.3g}) but is confounded with the declared model: {}", e.name,
                       e.p_value, e.confounded);
  if (!e.rival.empty())
    return fmt::format("{} explains the residual (p = {:.3g}) but cannot be told apart from {}", e.name, e.p_value,
                       e.rival);
  if (!(e.loo < e.loo_before))  // NaN (not estimable) refuses too
    return fmt::format("{} fits better in-sample (p = {:.3g}) but does not improve the leave-one-condition-out "
                       "RMSE{} ({:.4g} vs {:.4g}{})", e.name, e.p_value, e.loo_scope, e.loo, e.loo_before,
                       e.loo_estimable ? "" : ": not estimable with some condition left out");
  return "";
}

Decision first_accepted(std::size_t candidates, const std::function<std::string(std::size_t)>& check) {
  Decision d;
  for (std::size_t i = 0; i < candidates; ++i) {
    std::string why = check(i);
    if (why.empty()) {
      d.chosen = i;
      return d;
    }
    d.refusals.push_back(std::move(why));
  }
  return d;
}

std::string nothing_added(const std::string& residual_text, const Decision& d) {
  if (d.refusals.empty()) return residual_text + " and no candidate could be evaluated; nothing was added.";
  std::string others;
  if (d.refusals.size() > 1)
    others = fmt::format(" The other {} candidate(s) were tried in rank order and refused too.", d.refusals.size() - 1);
  return fmt::format("{}, but no candidate passes every check: {}. Nothing was added.{}", residual_text,
                     d.refusals.front(), others);
}

}  // namespace granum::trace::detail
