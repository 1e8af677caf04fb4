#pragma once
// A fully specified surrogate ("variant"): a design matrix on the observations, a response transform, and an
// optional fixed offset on the fitting scale. Fitting a variant = least squares of g(y) - offset on X; its
// predictions are back-transformed to the response's original scale, where every error of the trace is measured.
// The likelihood is that of the original-scale data (it includes the Jacobian of g), so a transformed and an
// untransformed model can be compared by AIC/BIC and likelihood ratio.
#include <vector>

#include <Eigen/Core>

#include "granum/trace/linear_fit.hpp"
#include "granum/trace/transform.hpp"

namespace granum::trace {

struct Variant {
  Eigen::MatrixXd x;        // n × p on the observations
  Transform transform;      // identity unless a transform is switched on
  Eigen::VectorXd offset;   // empty, or n values added to the fitted linear predictor (finite differences)
};

struct VariantFit {
  LinearFit lin;
  Eigen::VectorXd z;          // fitting-scale response, all rows
  Eigen::VectorXd predicted;  // original scale, all rows (NaN where the back-transform is undefined)
  double loglik = 0;          // Gaussian log-likelihood of the fitted rows on the original scale (MLE sigma)
  bool valid = true;          // false when the transform is undefined for some fitted response
};

std::vector<int> all_rows(int n);
VariantFit fit_variant(const Variant& v, const Eigen::VectorXd& y, const std::vector<int>& rows);
// Predictions of a fitted variant at new rows of the design matrix (with their offsets), original scale.
Eigen::VectorXd predict_variant(const VariantFit& f, const Transform& t, const Eigen::MatrixXd& x_new,
                                const Eigen::VectorXd& offset_new = {});

// -n/2 (log(2 pi SSE/n) + 1) + sum log g'(y): the profile over beta and sigma of the Gaussian likelihood.
double gaussian_loglik(double sse, int n, double log_jacobian);

// Profile likelihood of a transform strength over `rows` (declared design matrix x): the maximiser and the
// likelihood-ratio interval {theta : 2 (l_max - l(theta)) <= chi2_1(level)}. An end that reaches the edge of the
// family's range is reported open.
struct TransformProfile {
  double strength = 0, loglik_max = 0;
  double ci_low = 0, ci_high = 0;
  bool low_open = false, high_open = false;
  bool valid = false;  // false when the family is not defined on these responses
};
TransformProfile profile_transform(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, TransformKind kind,
                                   const std::vector<int>& rows, double level = 0.95, bool with_interval = true);

// Upper tail of chi-square with 1 degree of freedom: P(X > x) = erfc(sqrt(x/2)).
double chi2_1_pvalue(double x);
double chi2_1_quantile(double level);  // e.g. 3.841 at 0.95

}  // namespace granum::trace
