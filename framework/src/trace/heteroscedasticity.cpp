// Heteroscedastic noise. Unequal replicate spread across conditions is a property of the noise, not a missing
// mean effect; but it miscalibrates the lack-of-fit test (pooled pure error is dominated by the conditions with
// most replicates, typically the quiet centre), which would then "find" effects that are only noise. The trace
// tests it (Brown-Forsythe: one-way ANOVA of |y - condition median|), and when it is present gates on a weighted
// lack-of-fit test, with weights 1/sigma^2(x) from a smooth log-variance model (intercept, main effects and squares
// of the coded factors, fitted to the condition log-variances), leaving the mean model itself alone.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// Lack of fit of a weighted least-squares fit: rows of X, z and the cell-means model scaled by sqrt(w).
LackOfFit weighted_lack_of_fit(const TraceData& d, const Eigen::MatrixXd& x, const Eigen::VectorXd& z,
                               const Eigen::VectorXd& w) {
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::MatrixXd sat = sw.asDiagonal() * group_indicators(d.condition, d.groups());
  LackOfFit r;
  const LinearFit fit = fit_linear(sw.asDiagonal() * x, sw.cwiseProduct(z));
  const LinearFit pe = fit_linear(sat, sw.cwiseProduct(z));
  r.ss_pure_error = pe.sse;
  r.df_pure_error = pe.df();
  r.ss_lack_of_fit = std::max(0.0, fit.sse - pe.sse);
  r.df_lack_of_fit = pe.rank - fit.rank;
  if (r.df_pure_error <= 0 || r.df_lack_of_fit <= 0) {
    r.message = "not testable";
    r.f = r.p_value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.testable = true;
  r.f = (r.ss_lack_of_fit / r.df_lack_of_fit) / (r.ss_pure_error / r.df_pure_error);
  r.p_value = study::f_pvalue(r.f, r.df_lack_of_fit, r.df_pure_error);
  return r;
}
}  // namespace

Heteroscedasticity check_heteroscedasticity(const TraceData& d, const SurrogateModel& m, const ModelForm& declared,
                                            const TraceOptions& o) {
  Heteroscedasticity h;
  std::vector<int> conds;
  for (int g = 0; g < d.groups(); ++g)
    if (d.rows_of(g).size() >= 2) conds.push_back(g);
  if (conds.size() < 3) { h.message = "fewer than three replicated conditions"; return h; }
  // Brown-Forsythe.
  std::vector<std::vector<double>> dev;
  std::vector<double> sd;
  for (int g : conds) {
    std::vector<double> v;
    for (int r : d.rows_of(g)) v.push_back(d.y(r));
    const double med = median(v);
    double mean = 0, ss = 0;
    for (double y : v) mean += y / static_cast<double>(v.size());
    for (double y : v) ss += (y - mean) * (y - mean);
    sd.push_back(std::sqrt(ss / static_cast<double>(v.size() - 1)));
    for (double& y : v) y = std::abs(y - med);
    // With an odd count one deviation is a structural zero (the median itself), which makes the test very
    // conservative for small groups; it is removed (Hines & O'Hara Hines 2000).
    if (v.size() % 2 == 1) v.erase(std::min_element(v.begin(), v.end()));
    dev.push_back(v);
  }
  double grand = 0, nt = 0;
  for (const auto& v : dev) for (double z : v) { grand += z; nt += 1; }
  grand /= nt;
  double ssb = 0, ssw = 0;
  for (const auto& v : dev) {
    double mz = 0;
    for (double z : v) mz += z / static_cast<double>(v.size());
    ssb += static_cast<double>(v.size()) * (mz - grand) * (mz - grand);
    for (double z : v) ssw += (z - mz) * (z - mz);
  }
  h.df1 = static_cast<double>(conds.size()) - 1;
  h.df2 = nt - static_cast<double>(conds.size());
  const double lo = *std::min_element(sd.begin(), sd.end()), hi = *std::max_element(sd.begin(), sd.end());
  h.sd_ratio = lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
  if (!(ssw > 0) || h.df2 <= 0) { h.message = "no spread within conditions"; return h; }
  h.testable = true;
  h.f = (ssb / h.df1) / (ssw / h.df2);
  h.p_value = study::f_pvalue(h.f, h.df1, h.df2);
  h.detected = h.p_value < o.alpha;
  if (!h.detected) {
    h.message = fmt::format("replicate spread is homogeneous across conditions (Brown-Forsythe F = {:.3g}, p = {:.3g})",
                            h.f, h.p_value);
    return h;
  }
  h.message = fmt::format("replicate spread differs across conditions (Brown-Forsythe F = {:.3g} on ({:g}, {:g}) df, "
                          "p = {:.3g}; sd ratio {:.3g}): heteroscedastic noise, not a mean effect", h.f, h.df1, h.df2,
                          h.p_value, h.sd_ratio);
  if (!o.fit_weights) return h;
  // Log-variance model over the replicated conditions, weights = degrees of freedom of each variance; the
  // expected log of a chi2_nu / nu variable (digamma(nu/2) - log(nu/2)) is removed so that the fit is unbiased.
  const long k = static_cast<long>(d.factors.size());
  auto coded = [&](const Eigen::VectorXd& xa, long f) { return m.coding[static_cast<std::size_t>(f)].code(xa(f)); };
  const long ncond = static_cast<long>(conds.size());
  long cols = 1 + 2 * k;
  if (ncond < cols + 2) cols = 1 + k;
  if (ncond < cols + 2) { h.message += "; too few replicated conditions to fit weights"; return h; }
  auto features = [&](const Eigen::VectorXd& xa) {
    Eigen::VectorXd r(cols);
    r(0) = 1;
    for (long f = 0; f < k; ++f) {
      r(1 + f) = coded(xa, f);
      if (cols > 1 + k) r(1 + k + f) = coded(xa, f) * coded(xa, f);
    }
    return r;
  };
  Eigen::MatrixXd fx(ncond, cols);
  Eigen::VectorXd fy(ncond), fw(ncond);
  const double floor_var = 1e-12 * (hi * hi + 1e-300);
  for (long c = 0; c < ncond; ++c) {
    const double nu = static_cast<double>(d.rows_of(conds[static_cast<std::size_t>(c)]).size()) - 1;
    const double s2 = std::max(sd[static_cast<std::size_t>(c)] * sd[static_cast<std::size_t>(c)], floor_var);
    fx.row(c) = features(d.conditions.row(conds[static_cast<std::size_t>(c)]).transpose()).transpose();
    fy(c) = std::log(s2) - (study::digamma(nu / 2) - std::log(nu / 2));
    fw(c) = std::sqrt(nu);
  }
  const LinearFit vf = fit_linear(fw.asDiagonal() * fx, fw.cwiseProduct(fy));
  Eigen::VectorXd w(d.n());
  for (int i = 0; i < d.n(); ++i) w(i) = std::exp(-features(d.x.row(i).transpose()).dot(vf.beta));
  w /= w.mean();
  h.weighted_lack_of_fit = weighted_lack_of_fit(d, declared.x, d.y, w);
  h.weighted = h.weighted_lack_of_fit.testable;
  if (h.weighted) h.weights = w;  // the outlying-condition test weighs the condition means by them too
  if (h.weighted)
    h.message += fmt::format("; weighted lack of fit F = {:.3g} on ({:g}, {:g}) df, p = {:.3g}",
                             h.weighted_lack_of_fit.f, h.weighted_lack_of_fit.df_lack_of_fit,
                             h.weighted_lack_of_fit.df_pure_error, h.weighted_lack_of_fit.p_value);
  return h;
}

}  // namespace granum::trace::detail
