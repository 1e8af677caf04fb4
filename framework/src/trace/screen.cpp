// Score (Lagrange-multiplier) screen: how strongly the declared fit's likelihood wants a candidate switched on,
// computed from the restricted (declared) fit alone, so that many candidates cost one fit plus a few vector
// operations each; and the Holm correction for testing a family of candidates.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

void score_test(CandidateResult& r, const SurrogateModel& m, const TraceData& d, const VariantFit& declared) {
  const Candidate& c = r.candidate;
  const int n = d.n();
  const Eigen::MatrixXd x0 = declared_matrix(m, d.x);
  r.screened = false;
  if (c.is_linear()) {
    // LM = n (e's)^2 / (e'e s's), s = the candidate column with the declared columns projected out: the score of
    // theta at 0 squared over its information, with sigma^2 at its restricted MLE e'e/n.
    const Eigen::VectorXd col = candidate_column(m, d, c);
    const LinearFit proj = fit_linear(x0, col);
    const Eigen::VectorXd s = col - x0 * proj.beta;
    const Eigen::VectorXd e = d.y - x0 * declared.lin.beta;
    const double ss = s.squaredNorm(), ee = e.squaredNorm();
    const double ref = (col.array() - col.mean()).matrix().squaredNorm();
    if (!(ss > 1e-18 * std::max(ref, 1e-300)) || !(ee > 0)) return;  // aliased, or a perfect fit
    r.score_statistic = n * std::pow(e.dot(s), 2) / (ee * ss);
  } else {
    // Transforms: score and observed information of the profile log-likelihood (beta and sigma profiled out,
    // Jacobian included) by central differences at the off value; the families are smooth through it.
    const double h = 1e-3, s0 = c.off_value();
    const StrengthRange range = strength_range(c.transform, d.y);
    if (range.empty() || !(range.lo < s0 - h && s0 + h < range.hi)) return;
    auto ll = [&](double s) { return fit_variant(Variant{x0, Transform{c.transform, s}, {}}, d.y, all_rows(n)).loglik; };
    const double lm = ll(s0 - h), l0 = ll(s0), lp = ll(s0 + h);
    const double score = (lp - lm) / (2 * h), info = -(lp - 2 * l0 + lm) / (h * h);
    if (!std::isfinite(score) || !(info > 0)) return;
    r.score_statistic = score * score / info;
    r.score_information = info;
  }
  r.score_p = chi2_1_pvalue(r.score_statistic);
  r.screened = true;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m, 1.0);
  double running = 0;  // step-down: adjusted p values are monotone in the order of the raw ones
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adj[order[k]] = running;
  }
  return adj;
}

}  // namespace granum::trace::detail
