// Lack of fit against pure error, and the error summary reported before and after a candidate is added.
#include <cmath>
#include <limits>

#include "granum/core/types.hpp"
#include "granum/study/distributions.hpp"
#include "trace/trace_internal.hpp"

namespace granum::trace {

LackOfFit lack_of_fit(const TraceData& data, const Eigen::MatrixXd& x, const Eigen::VectorXd& z,
                      const Eigen::MatrixXd& extra) {
  LackOfFit r;
  const LinearFit fit = fit_linear(x, z);
  // Saturated model: one mean per condition plus the non-factor columns (a drift or covariate varies within a
  // condition, so it also explains part of what would otherwise be pure error).
  Eigen::MatrixXd sat = group_indicators(data.condition, data.groups());
  if (extra.cols() > 0) {
    sat.conservativeResize(Eigen::NoChange, sat.cols() + extra.cols());
    sat.rightCols(extra.cols()) = extra;
  }
  const LinearFit pe = fit_linear(sat, z);
  r.ss_pure_error = pe.sse;
  r.df_pure_error = pe.df();
  r.ss_lack_of_fit = std::max(0.0, fit.sse - pe.sse);
  r.df_lack_of_fit = pe.rank - fit.rank;
  if (r.df_pure_error <= 0) {
    r.message = "no replicated conditions: the residual cannot be compared with replicate noise";
    r.f = r.p_value = kNaN;
    return r;
  }
  if (r.df_lack_of_fit <= 0) {
    r.message = "the model has as many parameters as conditions: no degrees of freedom for lack of fit";
    r.f = r.p_value = kNaN;
    return r;
  }
  r.testable = true;
  r.f = (r.ss_lack_of_fit / r.df_lack_of_fit) / (r.ss_pure_error / r.df_pure_error);
  r.p_value = study::f_pvalue(r.f, r.df_lack_of_fit, r.df_pure_error);
  return r;
}

namespace detail {

ErrorSummary error_summary(const ModelForm& f, const TraceData& d, const VariantFit& fit, const Transform& t) {
  ErrorSummary e;
  const int n = d.n();
  const Eigen::VectorXd res = d.y - fit.predicted;
  e.rmse = std::sqrt(res.squaredNorm() / n);
  const Eigen::VectorXd cres = condition_means(d, res);
  e.max_abs = cres.cwiseAbs().maxCoeff();

  const Eigen::VectorXd loo = loo_condition_predictions(f, d, e.loo_estimable);
  if (e.loo_estimable) {
    const Eigen::VectorXd lres = d.y - loo;
    e.loo_rmse = std::sqrt(lres.squaredNorm() / n);
    e.loo_max_abs = condition_means(d, lres).cwiseAbs().maxCoeff();
  } else {
    e.loo_rmse = e.loo_max_abs = std::numeric_limits<double>::infinity();
  }

  // Pure error of the data on the original scale (it does not depend on the model).
  const LinearFit pe = fit_linear(group_indicators(d.condition, d.groups()), d.y);
  e.pure_error_sd = pe.df() > 0 ? std::sqrt(pe.sse / pe.df()) : kNaN;
  e.pure_error_relative = e.rmse / e.pure_error_sd;

  // PRESS with the transform strength held at its fitted value: leave-one-observation-out on the fitting scale
  // by the hat-matrix identity, back-transformed.
  const Eigen::VectorXd h = leverages(f.x, fit.lin);
  const Eigen::VectorXd eta = f.x * fit.lin.beta;
  double press = 0;
  for (int i = 0; i < n; ++i) {
    if (h(i) >= 1.0 - 1e-10) { press = kNaN; break; }
    const double z_loo = fit.z(i) - (fit.z(i) - eta(i)) / (1.0 - h(i));
    const double y_loo = t.inverse(z_loo);
    press += (d.y(i) - y_loo) * (d.y(i) - y_loo);
  }
  e.press = press;
  const double sst = (d.y.array() - d.y.mean()).matrix().squaredNorm();
  e.pred_r2 = 1.0 - press / sst;
  e.r2 = 1.0 - res.squaredNorm() / sst;
  e.lack_of_fit = lack_of_fit(d, f.x, fit.z, f.nonfactor);
  return e;
}

}  // namespace detail
}  // namespace granum::trace
