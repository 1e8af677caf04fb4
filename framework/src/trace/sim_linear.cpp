// The linearised model of the simulation-backed trace: weighted least squares on condition means, with the
// variance of every residual made of the measurement's pure error AND the simulations' run-to-run noise (which
// the fitted combination of run means carries), the lack-of-fit test against both, and the before/after errors.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "granum/study/distributions.hpp"
#include "granum/study/linear_fit.hpp"
#include "trace/sim_internal.hpp"

namespace granum::trace::sim {

namespace {

// A column whose part orthogonal to the earlier ones is below this share of its norm is aliased: the design
// cannot estimate it (the study module's rank rule, shared by every least-squares fit of the trace).
constexpr double kAliasTolerance = 1e-9;

// Satterthwaite: degrees of freedom of s2e / n + s2m / R from those of its two estimates.
double satterthwaite(const Problem& p) {
  const double va = p.s2e / p.n.mean(), vb = p.s2m / p.R;
  double denom = 0;
  if (p.dfe > 0) denom += va * va / p.dfe;
  if (p.dfm > 0) denom += vb * vb / p.dfm;
  return denom > 0 ? (va + vb) * (va + vb) / denom : 0;
}

// The prediction at condition `left` from a fit without it. A column that is zero on every remaining condition
// (an effect seen only where the left-out condition is) carries no information there: its coefficient stays at 0,
// so the left-out condition is predicted as if the effect were off — the honest out-of-sample prediction.
Eigen::VectorXd loo_prediction(const Problem& p, const Columns& X, const std::vector<bool>& use, Eigen::Index left) {
  const Eigen::MatrixXd& D = X.D;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < D.cols(); ++k) {
    double on_used = 0, all = 0;
    for (Eigen::Index c = 0; c < D.rows(); ++c) {
      all += D(c, k) * D(c, k);
      if (use[static_cast<std::size_t>(c)]) on_used += D(c, k) * D(c, k);
    }
    if (on_used > 1e-20 * (all + 1e-300)) keep.push_back(k);
  }
  Columns Xk{Eigen::MatrixXd(D.rows(), static_cast<Eigen::Index>(keep.size())),
             Eigen::VectorXd(static_cast<Eigen::Index>(keep.size())), Eigen::VectorXd(static_cast<Eigen::Index>(keep.size()))};
  for (std::size_t i = 0; i < keep.size(); ++i) {
    Xk.D.col(static_cast<Eigen::Index>(i)) = D.col(keep[i]);
    Xk.lo(static_cast<Eigen::Index>(i)) = X.lo(keep[i]);
    Xk.hi(static_cast<Eigen::Index>(i)) = X.hi(keep[i]);
  }
  const Fit f = fit(p, Xk, use);
  return Eigen::VectorXd::Constant(1, f.ok ? f.pred(left) : NAN);
}

}  // namespace

Eigen::VectorXd residual_variance(const Problem& p) {
  Eigen::VectorXd v(p.ybar.size());
  for (Eigen::Index c = 0; c < v.size(); ++c) v(c) = p.s2e / p.n(c) + p.s2m / p.R;
  return v;
}

double wdot(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w) {
  return (a.array() * b.array() * w.array()).sum();
}

Eigen::VectorXd project_out(const Eigen::VectorXd& a, const Eigen::MatrixXd& J, const Eigen::VectorXd& w) {
  if (J.cols() == 0) return a;
  const Eigen::VectorXd sw = w.array().sqrt();
  const Eigen::MatrixXd A = sw.asDiagonal() * J;
  // The projection on the columns' span: an aliased column adds nothing to it, so its coefficient stays 0.
  return a - J * study::fit_linear(A, sw.asDiagonal() * a, kAliasTolerance, false).beta;
}

Fit fit(const Problem& p, const Columns& X, const std::vector<bool>& use) {
  Fit f;
  const Eigen::MatrixXd& D = X.D;
  const Eigen::Index C = p.ybar.size(), q = D.cols();
  std::vector<Eigen::Index> rows;
  for (Eigen::Index c = 0; c < C; ++c)
    if (use[static_cast<std::size_t>(c)]) rows.push_back(c);
  const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
  if (m < q) return f;
  // Weights from the noise at the start point, the same for every model compared: letting a fit's own
  // extrapolation inflate its prediction variance would reward extrapolating (a lower chi2 for a wilder secant).
  const Eigen::VectorXd var = residual_variance(p);
  Eigen::MatrixXd A(m, q);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index c = rows[static_cast<std::size_t>(i)];
    const double sw = 1 / std::sqrt(var(c));
    A.row(i) = sw * D.row(c);
    b(i) = sw * (p.ybar(c) - p.m0(c));
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(q);
  f.at_bound.assign(static_cast<std::size_t>(q), false);
  f.cov = Eigen::MatrixXd::Zero(q, q);
  if (q > 0) {
    if (study::fit_linear(A, b, kAliasTolerance, false).rank < q) return f;
    // Bounded least squares by an active set: a coefficient that leaves its range is fixed at the bound it
    // crossed (the worst first) and the others refitted, so the calibration stays where the parameters are
    // physical and where the finite differences were taken.
    for (Eigen::Index pass = 0; pass <= q; ++pass) {
      std::vector<Eigen::Index> free;
      Eigen::VectorXd rhs = b;
      for (Eigen::Index k = 0; k < q; ++k) {
        if (f.at_bound[static_cast<std::size_t>(k)]) rhs -= A.col(k) * beta(k);
        else free.push_back(k);
      }
      Eigen::MatrixXd Af(m, static_cast<Eigen::Index>(free.size()));
      for (std::size_t i = 0; i < free.size(); ++i) Af.col(static_cast<Eigen::Index>(i)) = A.col(free[i]);
      // The free columns are a subset of full-rank columns: none is aliased, so the solver's covariance is
      // (Af' Af)^-1 over all of them.
      const study::LinearFit lf = study::fit_linear(Af, rhs, kAliasTolerance);
      double worst = 0;
      Eigen::Index wk = -1;
      for (std::size_t i = 0; i < free.size(); ++i) {
        const Eigen::Index k = free[i];
        beta(k) = lf.beta(static_cast<Eigen::Index>(i));
        const double over = std::max(beta(k) - X.hi(k), X.lo(k) - beta(k)) / (X.hi(k) - X.lo(k) + 1e-300);
        if (over > worst) worst = over, wk = k;
      }
      if (wk < 0) {
        for (std::size_t i = 0; i < free.size(); ++i)
          for (std::size_t j = 0; j < free.size(); ++j)
            f.cov(free[i], free[j]) = lf.xtx_inverse(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        break;
      }
      beta(wk) = std::min(X.hi(wk), std::max(X.lo(wk), beta(wk)));
      f.at_bound[static_cast<std::size_t>(wk)] = true;
    }
  }
  f.beta = beta;
  f.se = f.cov.diagonal().cwiseSqrt();
  f.pred = p.m0 + D * beta;
  f.var = var;
  f.chi2 = 0;
  for (Eigen::Index c : rows) f.chi2 += (p.ybar(c) - f.pred(c)) * (p.ybar(c) - f.pred(c)) / var(c);
  f.df2 = satterthwaite(p);
  f.ok = true;
  return f;
}

SimResidualTest residual_test(const Problem& p, const Fit& f, int q, double alpha, const std::string& basis) {
  SimResidualTest r;
  r.basis = basis;
  r.df1 = static_cast<double>(p.ybar.size() - q);
  r.df2 = f.df2;
  r.chi2 = f.chi2;
  if (p.dfe <= 0) {
    r.message = "no replicated measurement: no pure error to test against";
    return r;
  }
  if (r.df1 <= 0) {
    r.message = "as many fitted parameters as measured conditions: no degrees of freedom for lack of fit";
    return r;
  }
  r.testable = true;
  r.f = r.chi2 / r.df1;
  r.p_value = study::f_pvalue(r.f, r.df1, r.df2);
  r.significant = r.p_value < alpha;
  return r;
}

SimError linearised_error(const Problem& p, const Columns& X, const Fit& f) {
  SimError e;
  e.basis = "linearised";
  const Eigen::Index C = p.ybar.size();
  double ss = 0, ss_loo = 0;
  for (Eigen::Index c = 0; c < C; ++c) {
    for (double y : p.obs[static_cast<std::size_t>(c)]) ss += (y - f.pred(c)) * (y - f.pred(c));
    e.max_abs = std::max(e.max_abs, std::abs(p.ybar(c) - f.pred(c)));
    std::vector<bool> use(static_cast<std::size_t>(C), true);
    use[static_cast<std::size_t>(c)] = false;
    const Eigen::VectorXd pred = loo_prediction(p, X, use, c);
    if (!std::isfinite(pred(0))) {
      e.loo_estimable = false;
      continue;
    }
    for (double y : p.obs[static_cast<std::size_t>(c)]) ss_loo += (y - pred(0)) * (y - pred(0));
  }
  e.rmse = std::sqrt(ss / p.nobs);
  e.loo_rmse = e.loo_estimable ? std::sqrt(ss_loo / p.nobs) : NAN;
  e.pure_error_sd = std::sqrt(p.s2e);
  e.relative = e.pure_error_sd > 0 ? e.rmse / e.pure_error_sd : NAN;
  return e;
}

SimError simulated_error(const Problem& p, const Eigen::VectorXd& sim, const SimError& linearised) {
  SimError e;
  e.basis = "simulated";
  double ss = 0;
  for (Eigen::Index c = 0; c < p.ybar.size(); ++c) {
    for (double y : p.obs[static_cast<std::size_t>(c)]) ss += (y - sim(c)) * (y - sim(c));
    e.max_abs = std::max(e.max_abs, std::abs(p.ybar(c) - sim(c)));
  }
  e.rmse = std::sqrt(ss / p.nobs);
  e.loo_rmse = linearised.loo_rmse;  // a leave-one-out through runs would cost a calibration per condition
  e.loo_estimable = linearised.loo_estimable;
  e.pure_error_sd = std::sqrt(p.s2e);
  e.relative = e.pure_error_sd > 0 ? e.rmse / e.pure_error_sd : NAN;
  return e;
}

SimResidualTest simulated_residual_test(const Problem& p, const Eigen::VectorXd& sim, int q, double alpha) {
  Fit f;
  f.pred = sim;
  f.var = residual_variance(p);
  for (Eigen::Index c = 0; c < p.ybar.size(); ++c) f.chi2 += (p.ybar(c) - sim(c)) * (p.ybar(c) - sim(c)) / f.var(c);
  f.df2 = satterthwaite(p);
  return residual_test(p, f, q, alpha, "simulated");
}

}  // namespace granum::trace::sim
