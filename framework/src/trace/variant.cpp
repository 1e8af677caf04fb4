// Fitting variants and profiling transform strengths.
#include "granum/trace/variant.hpp"

#include <cmath>
#include <functional>
#include <limits>


#include "granum/core/types.hpp"
#include "granum/study/distributions.hpp"

namespace granum::trace {

std::vector<int> all_rows(int n) {
  std::vector<int> r(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = i;
  return r;
}

double gaussian_loglik(double sse, int n, double log_jacobian) {
  if (!(sse > 0) || n <= 0) return kNaN;
  return -0.5 * n * (std::log(2.0 * M_PI * sse / n) + 1.0) + log_jacobian;
}

double chi2_1_pvalue(double x) {
  if (std::isnan(x)) return kNaN;
  if (x <= 0) return 1.0;
  return std::erfc(std::sqrt(0.5 * x));
}

double chi2_1_quantile(double level) {
  return study::chi2_quantile(level, 1.0);
}

VariantFit fit_variant(const Variant& v, const Eigen::VectorXd& y, const std::vector<int>& rows) {
  VariantFit f;
  f.z = v.transform.forward(y);
  Eigen::VectorXd target = f.z;
  if (v.offset.size()) target -= v.offset;
  double jac = 0;
  for (int r : rows) {
    if (!std::isfinite(target(r))) f.valid = false;
    jac += v.transform.log_derivative(y(r));
  }
  if (!f.valid) {
    f.predicted = Eigen::VectorXd::Constant(y.size(), kNaN);
    f.loglik = kNaN;
    return f;
  }
  f.lin = fit_linear_rows(v.x, target, rows);
  Eigen::VectorXd eta = v.x * f.lin.beta;
  if (v.offset.size()) eta += v.offset;
  f.predicted = v.transform.inverse(eta);
  f.loglik = gaussian_loglik(f.lin.sse, static_cast<int>(rows.size()), jac);
  return f;
}

Eigen::VectorXd predict_variant(const VariantFit& f, const Transform& t, const Eigen::MatrixXd& x_new,
                                const Eigen::VectorXd& offset_new) {
  Eigen::VectorXd eta = x_new * f.lin.beta;
  if (offset_new.size()) eta += offset_new;
  return t.inverse(eta);
}

namespace {
// fit_variant()'s log-likelihood of the variant (x, transform kind at strength s, no offset), -inf where it is
// not defined; the same numbers without copying x, back-transforming the predictions or inverting X'X, which a
// profile (hundreds of strengths per candidate) does not use.
double loglik_at(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, TransformKind kind, double s,
                 const std::vector<int>& rows) {
  const Transform t{kind, s};
  const Eigen::VectorXd z = t.forward(y);
  bool valid = true;
  double jac = 0;
  for (int r : rows) {
    if (!std::isfinite(z(r))) valid = false;
    jac += t.log_derivative(y(r));
  }
  if (!valid) return -std::numeric_limits<double>::infinity();
  const LinearFit lin = fit_linear_rows(x, z, rows, 1e-9, false);
  const double loglik = gaussian_loglik(lin.sse, static_cast<int>(rows.size()), jac);
  return std::isfinite(loglik) ? loglik : -std::numeric_limits<double>::infinity();
}

// Golden-section maximisation on [a, b] (the profile is smooth and, after the grid search, unimodal there).
double golden_max(const std::function<double(double)>& fn, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = fn(c), fd = fn(d);
  for (int it = 0; it < 60 && (b - a) > 1e-9 * (1.0 + std::abs(a) + std::abs(b)); ++it) {
    if (fc > fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = fn(c); }
    else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = fn(d); }
  }
  return 0.5 * (a + b);
}

// Root of fn(theta) = 0 between inside (fn > 0) and outside (fn <= 0), by bisection.
double bisect(const std::function<double(double)>& fn, double inside, double outside) {
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (inside + outside);
    if (fn(m) > 0) inside = m; else outside = m;
  }
  return 0.5 * (inside + outside);
}
}  // namespace

TransformProfile profile_transform(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, TransformKind kind,
                                   const std::vector<int>& rows, double level, bool with_interval) {
  TransformProfile p;
  Eigen::VectorXd yr(static_cast<long>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) yr(static_cast<long>(i)) = y(rows[i]);
  const StrengthRange range = strength_range(kind, yr);
  if (range.empty()) return p;
  auto ll = [&](double s) { return loglik_at(x, y, kind, s, rows); };
  // Grid first: the profile can have a second local maximum near the edge of the family.
  const int grid = 80;
  double best_s = range.lo, best_l = -std::numeric_limits<double>::infinity();
  const double step = (range.hi - range.lo) / grid;
  for (int i = 0; i <= grid; ++i) {
    const double s = range.lo + i * step;
    const double l = ll(s);
    if (l > best_l) { best_l = l; best_s = s; }
  }
  if (!std::isfinite(best_l)) return p;
  const double a = std::max(range.lo, best_s - step), b = std::min(range.hi, best_s + step);
  const double s_opt = golden_max(ll, a, b);
  const double l_opt = ll(s_opt);
  if (l_opt >= best_l) { best_s = s_opt; best_l = l_opt; }
  p.strength = best_s;
  p.loglik_max = best_l;
  p.valid = true;
  if (!with_interval) return p;
  const double cut = 0.5 * chi2_1_quantile(level);
  auto inside = [&](double s) { return ll(s) - (best_l - cut); };
  // Walk outwards on the grid to the first point outside, then bisect.
  p.ci_low = range.lo; p.low_open = true;
  for (double s = best_s - step; s >= range.lo - 1e-12; s -= step)
    if (inside(s) <= 0) { p.ci_low = bisect(inside, std::min(best_s, s + step), s); p.low_open = false; break; }
  p.ci_high = range.hi; p.high_open = true;
  for (double s = best_s + step; s <= range.hi + 1e-12; s += step)
    if (inside(s) <= 0) { p.ci_high = bisect(inside, std::max(best_s, s - step), s); p.high_open = false; break; }
  return p;
}

}  // namespace granum::trace
