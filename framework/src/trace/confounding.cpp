// Confounding of a candidate with the declared terms. A linear candidate whose column is nearly a combination
// of declared columns (VIF >= 10) or nearly one declared term (|cos| above the not-separable threshold) has its
// strength estimated only from the small part the declared terms cannot mimic: any misfit of those terms leaks
// into it, so the trace refuses the attribution and names the one run that would separate them best. The same
// holds the other way: an effect of a confounded column (a covariate that tracks a factor) is absorbed by the
// declared coefficients and leaves no lack of fit, so confounding is reported for every linear candidate and every
// declared covariate before the lack-of-fit gate, not only when a residual is left.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granum/core/types.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

std::string point_text(const std::vector<std::string>& f, const Eigen::VectorXd& x) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += fmt::format("{}{} = {:g}", i ? ", " : "", f[i], x(static_cast<long>(i)));
  return s;
}

void collinearity(CandidateResult& r, const SurrogateModel& m, const TraceData& d) {
  r.vif = r.max_cos_declared = kNaN;
  if (!r.candidate.is_linear()) return;
  const Eigen::MatrixXd x0 = declared_matrix(m, d.x);
  const Eigen::VectorXd col = candidate_column(m, d, r.candidate);
  const LinearFit fit = fit_linear(x0, col);
  const double sst = (col.array() - col.mean()).matrix().squaredNorm();
  r.vif = fit.sse > 0 ? sst / fit.sse : std::numeric_limits<double>::infinity();
  r.max_cos_declared = 0;
  const auto names = m.term_names();
  for (long j = 0; j < x0.cols(); ++j) {
    if (m.terms[static_cast<std::size_t>(j)].is_intercept()) continue;
    const double c = std::abs(correlation(col, x0.col(j)));
    if (c > r.max_cos_declared) { r.max_cos_declared = c; r.closest_declared = names[static_cast<std::size_t>(j)]; }
  }
}

bool is_confounded(const CandidateResult& r, const TraceOptions& o) {
  if (!r.candidate.is_linear()) return false;
  return r.vif >= o.vif_limit || r.max_cos_declared > o.collinear_cos;
}

Confounding separating_run(const CandidateResult& r, const SurrogateModel& m, const TraceData& d) {
  Confounding c;
  c.candidate = r.candidate.name;
  c.declared_term = r.closest_declared;
  c.vif = r.vif;
  c.cos = r.max_cos_declared;
  const Eigen::VectorXd col = candidate_column(m, d, r.candidate);
  Eigen::MatrixXd xf = declared_matrix(m, d.x);
  xf.conservativeResize(Eigen::NoChange, xf.cols() + 1);
  xf.col(xf.cols() - 1) = col;
  const long t = xf.cols() - 1;
  const LinearFit fit = fit_linear(xf, d.y);
  const Eigen::MatrixXd& a = fit.xtx_inverse;
  if (fit.aliased[static_cast<std::size_t>(t)] || !(a(t, t) > 0)) {
    c.advice = fmt::format("{} is aliased with the declared terms: no run of this design separates them", c.candidate);
    return c;
  }
  // Values the candidate's column can take at a new run: its term value there; for drift the next run (order
  // max + 1); for a covariate its smallest or largest observed value (set independently of the factors).
  const Eigen::MatrixXd grid = level_grid(d);
  const Eigen::MatrixXd xg = declared_matrix(m, grid);
  std::vector<double> extra;
  const bool term = r.candidate.kind == CandidateKind::Term;
  if (r.candidate.kind == CandidateKind::Drift) {
    extra = {d.run_order->maxCoeff() + 1.0 - d.run_order->mean()};
  } else if (r.candidate.kind == CandidateKind::Covariate) {
    const Eigen::VectorXd& w = d.covariates.at(r.candidate.column);
    extra = {w.minCoeff() - w.mean(), w.maxCoeff() - w.mean()};
  }
  const Eigen::VectorXd term_at = term ? candidate_column_at(m, r.candidate, grid) : Eigen::VectorXd();
  const double mean_col = r.candidate.kind == CandidateKind::Drift ? d.run_order->mean()
                          : r.candidate.kind == CandidateKind::Covariate ? d.covariates.at(r.candidate.column).mean()
                                                                         : 0.0;
  double best = -1;
  for (long g = 0; g < grid.rows(); ++g) {
    const std::size_t nv = term ? 1 : extra.size();
    for (std::size_t k = 0; k < nv; ++k) {
      Eigen::VectorXd row(xf.cols());
      row.head(t) = xg.row(g).transpose();
      row(t) = term ? term_at(g) : extra[k];
      // Sherman-Morrison: one added row r lowers (X'X)^-1_tt by (A r)_t^2 / (1 + r'A r).
      const Eigen::VectorXd ar = a * row;
      const double red = ar(t) * ar(t) / (1.0 + row.dot(ar)) / a(t, t);
      if (red > best) {
        best = red;
        c.condition = grid.row(g).transpose();
        c.column_value = term ? kNaN : extra[k] + mean_col;
      }
    }
  }
  c.has_condition = best >= 0;
  c.variance_reduction = best;
  const std::string what = r.candidate.kind == CandidateKind::Drift
                               ? fmt::format(" as the next run (run order {:g})", c.column_value)
                           : r.candidate.kind == CandidateKind::Covariate
                               ? fmt::format(" with {} = {:g}", r.candidate.column, c.column_value)
                               : "";
  c.advice = fmt::format("{} is confounded with the declared {} (VIF {:.3g}, |cos| {:.3g}): an effect of it is "
                         "absorbed by the declared coefficients; one run at {}{} cuts the variance of its strength by "
                         "{:.0f} %; until then the residual is not attributed to it",
                         c.candidate, c.declared_term.empty() ? "terms" : "term " + c.declared_term, c.vif, c.cos,
                         point_text(d.factors, c.condition), what, 100.0 * best);
  return c;
}

std::vector<Confounding> confounded_columns(const SurrogateModel& m, const TraceData& d,
                                            const std::vector<Candidate>& candidates, const TraceOptions& o) {
  // The columns to check: the linear candidates, then each declared covariate that is not one of them (as the
  // candidate covariate:NAME it would be).
  std::vector<std::pair<Candidate, std::string>> columns;
  for (const auto& c : candidates)
    if (c.is_linear()) columns.emplace_back(c, "candidate");
  for (const auto& covariate : d.covariates) {
    const std::string& name = covariate.first;  // not a structured binding: clang 14 cannot capture one
    const bool is_candidate = std::any_of(candidates.begin(), candidates.end(), [&](const Candidate& c) {
      return c.kind == CandidateKind::Covariate && c.column == name;
    });
    if (!is_candidate) columns.emplace_back(parse_candidate("covariate:" + name, d.factors), "declared covariate");
  }
  std::vector<Confounding> out;
  for (const auto& [candidate, source] : columns) {
    CandidateResult r;
    r.candidate = candidate;
    collinearity(r, m, d);
    if (!is_confounded(r, o)) continue;
    Confounding c = separating_run(r, m, d);
    c.source = source;
    out.push_back(c);
  }
  return out;
}

}  // namespace granum::trace::detail
