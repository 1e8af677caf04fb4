// Least squares and ANOVA of response surfaces. The model matrix is built in coded units (which keeps it well
// conditioned and makes the coefficients comparable, as in the paper's Eq. 15) and solved by column-pivoting
// Householder QR.
#include "granum/study/response_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "granum/core/types.hpp"
#include "granum/study/distributions.hpp"
#include "granum/study/linear_fit.hpp"

namespace granum::study {

namespace {

Eigen::MatrixXd select_columns(const Eigen::MatrixXd& m, const std::vector<int>& cols) {
  Eigen::MatrixXd out(m.rows(), static_cast<long>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) out.col(static_cast<long>(c)) = m.col(cols[c]);
  return out;
}

double residual_ss(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) { return fit_linear(x, y, 1e-9, false).sse; }
}  // namespace

std::vector<int> replicate_groups(const Eigen::MatrixXd& x, double tol) {
  std::vector<int> group(static_cast<std::size_t>(x.rows()), -1);
  const double scale = x.size() ? x.cwiseAbs().maxCoeff() + 1e-300 : 1.0;
  int next = 0;
  for (long i = 0; i < x.rows(); ++i) {
    if (group[i] >= 0) continue;
    group[i] = next;
    for (long j = i + 1; j < x.rows(); ++j)
      if (group[j] < 0 && (x.row(i) - x.row(j)).cwiseAbs().maxCoeff() <= tol * scale) group[j] = next;
    ++next;
  }
  return group;
}

const AnovaRow* ResponseSurfaceFit::anova_row(const std::string& source) const {
  for (const auto& r : anova)
    if (r.source == source) return &r;
  return nullptr;
}

double ResponseSurfaceFit::coefficient(const std::string& term) const {
  for (const auto& e : estimates)
    if (e.term == term) return e.estimate;
  throw std::out_of_range(fmt::format("no model term '{}'", term));
}

ResponseSurfaceFit fit_response_surface(const Eigen::MatrixXd& x_actual, const Eigen::VectorXd& y,
                                        const std::vector<std::string>& factors,
                                        const std::vector<FactorCoding>& coding, const std::vector<Term>& terms,
                                        const FitOptions& options) {
  const long n = x_actual.rows();
  const long k = x_actual.cols();
  if (static_cast<long>(factors.size()) != k || static_cast<long>(coding.size()) != k)
    throw std::invalid_argument("fit_response_surface: one factor name and one coding per column are needed");
  if (y.size() != n) throw std::invalid_argument("fit_response_surface: as many responses as rows are needed");
  if (terms.empty() || !terms.front().is_intercept())
    throw std::invalid_argument("fit_response_surface: the term list must start with the intercept");
  for (const auto& t : terms)
    if (static_cast<long>(t.powers.size()) != k)
      throw std::invalid_argument("fit_response_surface: term with the wrong number of factor powers");
  if (!x_actual.allFinite() || !y.allFinite())
    throw std::invalid_argument("fit_response_surface: factor values and responses must be finite");
  for (const auto& c : coding)
    if (!(c.half_range() != 0.0) || !std::isfinite(c.half_range()))
      throw std::invalid_argument(fmt::format("fit_response_surface: factor '{}' has low == high", c.name));
  if (n < 1) throw std::invalid_argument("fit_response_surface: no data");

  ResponseSurfaceFit fit;
  fit.n = static_cast<int>(n);
  fit.x_actual = x_actual;
  fit.y = y;
  ResponseModel& model = fit.model;
  model.factors = factors;
  model.coding = coding;
  model.terms = terms;
  model.coefficients = Eigen::VectorXd::Zero(static_cast<long>(terms.size()));
  model.aliased.assign(terms.size(), false);

  Eigen::MatrixXd coded(n, k);
  for (long j = 0; j < k; ++j)
    for (long i = 0; i < n; ++i) coded(i, j) = coding[j].code(x_actual(i, j));
  const Eigen::MatrixXd full = model_matrix(terms, coded);

  // Aliasing in model order (as Design-Expert): a term whose column is (numerically) a combination of the
  // columns already kept is aliased and dropped; this also catches more terms than runs. The solver is the one
  // every least-squares fit of the study and the trace uses (linear_fit.hpp).
  const LinearFit ls = fit_linear(full, y, options.alias_tolerance);
  std::vector<int> kept;
  for (long t = 0; t < full.cols(); ++t) {
    if (ls.aliased[static_cast<std::size_t>(t)]) {
      model.aliased[t] = true;
      fit.aliased_terms.push_back(term_name(terms[t], factors));
    } else {
      kept.push_back(static_cast<int>(t));
    }
  }
  if (!fit.aliased_terms.empty()) {
    std::string list;
    for (const auto& a : fit.aliased_terms) { if (!list.empty()) list += ", "; list += a; }
    fit.warnings.push_back(fmt::format("model is rank deficient: aliased terms not estimated: {}", list));
  }

  const Eigen::MatrixXd X = select_columns(full, kept);
  const long p = X.cols();
  fit.rank = static_cast<int>(p);
  model.coefficients = ls.beta;
  fit.fitted = full * ls.beta;
  const Eigen::VectorXd e = y - fit.fitted;
  const Eigen::VectorXd h = leverages(full, ls);
  fit.xtx_inv = select_columns(select_columns(ls.xtx_inverse, kept).transpose(), kept);
  const Eigen::MatrixXd& xtx_inv = fit.xtx_inv;

  // Sums of squares.
  fit.mean = y.mean();
  fit.ss_total = (y.array() - fit.mean).square().sum();
  fit.ss_residual = e.squaredNorm();
  fit.ss_model = (fit.fitted.array() - fit.mean).square().sum();
  fit.df_total = static_cast<double>(n - 1);
  fit.df_model = static_cast<double>(p - 1);
  fit.df_residual = static_cast<double>(n - p);
  const double ms_res = fit.df_residual > 0 ? fit.ss_residual / fit.df_residual : kNaN;
  if (fit.df_residual <= 0)
    fit.warnings.push_back("no residual degrees of freedom: F tests and fit statistics are undefined");

  const std::vector<int> groups = replicate_groups(x_actual, options.replicate_tolerance);
  const int n_groups = groups.empty() ? 0 : *std::max_element(groups.begin(), groups.end()) + 1;
  {
    std::vector<double> sum(n_groups, 0.0), cnt(n_groups, 0.0);
    for (long i = 0; i < n; ++i) { sum[groups[i]] += y(i); cnt[groups[i]] += 1; }
    double ss = 0;
    for (long i = 0; i < n; ++i) {
      const double d = y(i) - sum[groups[i]] / cnt[groups[i]];
      ss += d * d;
    }
    fit.ss_pure_error = ss;
    fit.df_pure_error = static_cast<double>(n - n_groups);
    fit.df_lack_of_fit = fit.df_residual - fit.df_pure_error;
    fit.ss_lack_of_fit = fit.ss_residual - fit.ss_pure_error;
  }
  if (fit.df_pure_error <= 0) fit.warnings.push_back("no replicated design points: no pure error, no lack-of-fit test");

  const double ms_model = fit.df_model > 0 ? fit.ss_model / fit.df_model : kNaN;
  fit.anova.push_back(AnovaRow{"Model", fit.ss_model, fit.df_model, ms_model, ms_model / ms_res,
                               f_pvalue(ms_model / ms_res, fit.df_model, fit.df_residual)});

  // Partial (Type III) SS of each estimated term: extra residual SS when only that term is dropped.
  for (long c = 1; c < p; ++c) {
    std::vector<int> others;
    for (long d = 0; d < p; ++d)
      if (d != c) others.push_back(static_cast<int>(d));
    const double ss = std::max(0.0, residual_ss(select_columns(X, others), y) - fit.ss_residual);
    const double f = ss / ms_res;
    fit.anova.push_back(AnovaRow{term_name(terms[kept[c]], factors), ss, 1.0, ss, f, f_pvalue(f, 1.0, fit.df_residual)});
  }
  fit.anova.push_back(AnovaRow{"Residual", fit.ss_residual, fit.df_residual, ms_res, kNaN, kNaN});
  if (fit.df_pure_error > 0) {
    const double ms_pe = fit.ss_pure_error / fit.df_pure_error;
    if (fit.df_lack_of_fit > 0) {
      const double ms_lof = fit.ss_lack_of_fit / fit.df_lack_of_fit;
      const double f = ms_lof / ms_pe;
      fit.anova.push_back(AnovaRow{"Lack of Fit", fit.ss_lack_of_fit, fit.df_lack_of_fit, ms_lof, f,
                                   f_pvalue(f, fit.df_lack_of_fit, fit.df_pure_error)});
    }
    fit.anova.push_back(AnovaRow{"Pure Error", fit.ss_pure_error, fit.df_pure_error, ms_pe, kNaN, kNaN});
  }
  fit.anova.push_back(AnovaRow{"Cor Total", fit.ss_total, fit.df_total, kNaN, kNaN, kNaN});

  // Fit statistics (Design-Expert's "fit statistics" panel).
  fit.std_dev = std::sqrt(ms_res);
  fit.cv_percent = 100.0 * fit.std_dev / fit.mean;
  fit.r2 = fit.ss_total > 0 ? 1.0 - fit.ss_residual / fit.ss_total : kNaN;
  fit.adj_r2 = fit.ss_total > 0 ? 1.0 - ms_res / (fit.ss_total / fit.df_total) : kNaN;
  bool press_defined = true;
  double press = 0.0;
  for (long i = 0; i < n; ++i) {
    if (1.0 - h(i) <= 1e-12) { press_defined = false; break; }
    const double d = e(i) / (1.0 - h(i));
    press += d * d;
  }
  fit.press = press_defined ? press : kNaN;
  if (!press_defined) fit.warnings.push_back("a point has leverage 1: PRESS and predicted R² are undefined");
  fit.pred_r2 = fit.ss_total > 0 ? 1.0 - fit.press / fit.ss_total : kNaN;
  // Adequate precision: range of predictions over the mean prediction variance at the design points,
  // mean V(ŷ) = σ² trace(H)/n = p σ²/n.
  const double mean_var = ms_res * h.sum() / static_cast<double>(n);
  fit.adeq_precision = (fit.fitted.maxCoeff() - fit.fitted.minCoeff()) / std::sqrt(mean_var);

  // Residual diagnostics.
  ResidualDiagnostics& dg = fit.diagnostics;
  dg.residual = e;
  dg.leverage = h;
  dg.studentized_internal.resize(n);
  dg.studentized_external.resize(n);
  dg.cooks_distance.resize(n);
  for (long i = 0; i < n; ++i) {
    const double one_h = 1.0 - h(i);
    const double r = one_h > 1e-12 ? e(i) / (fit.std_dev * std::sqrt(one_h)) : kNaN;
    dg.studentized_internal(i) = r;
    const double dfe = fit.df_residual - 1.0;
    // s_(i)^2 = ((n-p) s^2 - e_i^2/(1-h_i)) / (n-p-1): R-student uses the variance without point i.
    const double s2i = dfe > 0 && one_h > 1e-12 ? (fit.ss_residual - e(i) * e(i) / one_h) / dfe : kNaN;
    dg.studentized_external(i) = s2i > 0 ? e(i) / std::sqrt(s2i * one_h) : kNaN;
    dg.cooks_distance(i) = one_h > 1e-12 ? r * r * h(i) / (static_cast<double>(p) * one_h) : kNaN;
  }

  // Coefficient table.
  const double tcrit = t_critical_two_sided(0.05, fit.df_residual);
  long c = 0;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    CoefficientEstimate ce;
    ce.term = term_name(terms[t], factors);
    if (model.aliased[t]) {
      ce.aliased = true;
      ce.estimate = ce.std_error = ce.t = ce.p = ce.ci95_low = ce.ci95_high = ce.vif = kNaN;
    } else {
      ce.estimate = ls.beta(static_cast<long>(t));
      ce.std_error = std::sqrt(ms_res * xtx_inv(c, c));
      ce.t = ce.estimate / ce.std_error;
      ce.p = t_pvalue_two_sided(ce.t, fit.df_residual);
      ce.ci95_low = ce.estimate - tcrit * ce.std_error;
      ce.ci95_high = ce.estimate + tcrit * ce.std_error;
      // VIF = (X'X)^-1_jj * sum (x_j - mean x_j)^2 (centred column), 1 for a term orthogonal to the others.
      ce.vif = t == 0 ? kNaN : xtx_inv(c, c) * (X.col(c).array() - X.col(c).mean()).square().sum();
      ++c;
    }
    fit.estimates.push_back(ce);
  }
  if (!is_hierarchical(terms))
    fit.warnings.push_back("model is not hierarchical: the equation in actual factors depends on the coding");
  return fit;
}

ResponseSurfaceFit fit_response_surface(const Eigen::MatrixXd& x_actual, const Eigen::VectorXd& y,
                                        const std::vector<std::string>& factors, const std::string& model_spec,
                                        const FitOptions& options) {
  std::vector<FactorCoding> coding;
  for (long j = 0; j < x_actual.cols(); ++j) {
    std::vector<double> v(x_actual.col(j).data(), x_actual.col(j).data() + x_actual.rows());
    coding.push_back(detect_coding(factors.at(static_cast<std::size_t>(j)), v));
  }
  return fit_response_surface(x_actual, y, factors, coding, parse_model(model_spec, factors), options);
}

}  // namespace granum::study
