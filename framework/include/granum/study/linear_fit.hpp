#pragma once
// Least squares on an arbitrary design matrix. fit_response_surface fits polynomial terms of the factors only; the
// trace also needs columns that are not functions of the factors (run order, a lurking covariate), fits on subsets
// of the rows (leave one condition out) and on a transformed response, and the mixed model (mixed_model.hpp) fits
// a whitened matrix, so this small solver works on a given matrix and row subset.
#include <vector>

#include <Eigen/Core>

namespace granum::study {

struct LinearFit {
  Eigen::VectorXd beta;        // one per column; 0 for columns dropped as aliased
  std::vector<bool> aliased;   // column is a linear combination of earlier columns (in column order)
  int rank = 0;
  int n = 0;                   // rows used
  double sse = 0;              // residual sum of squares
  Eigen::MatrixXd xtx_inverse; // (X'X)^-1 over the estimated columns, expanded (zero rows/cols for aliased)
  double df() const { return n - rank; }
  double sigma2() const { return df() > 0 ? sse / df() : 0.0; }
  double std_error(int column) const;  // sqrt(sigma2 * (X'X)^-1_jj); NaN for aliased or df = 0
};

// Fits z ~ X over all rows. Aliasing is decided in column order (a column is dropped when its part orthogonal
// to the earlier kept columns is below `tolerance` times its norm), so the declared model's columns go first.
// covariance = false: as for fit_linear_rows below.
LinearFit fit_linear(const Eigen::MatrixXd& x, const Eigen::VectorXd& z, double tolerance = 1e-9,
                     bool covariance = true);

// Same over the rows listed in `rows`. covariance = false leaves xtx_inverse zero (and std_error meaningless):
// for callers that need only beta and sse (a profile likelihood), which are the same numbers either way.
LinearFit fit_linear_rows(const Eigen::MatrixXd& x, const Eigen::VectorXd& z, const std::vector<int>& rows,
                          double tolerance = 1e-9, bool covariance = true);

// Diagonal of the hat matrix X (X'X)^-1 X' of a fit over all rows of x.
Eigen::VectorXd leverages(const Eigen::MatrixXd& x, const LinearFit& fit);

// Column indicators of groups (n × number of groups): the saturated "cell means" model of pure error.
Eigen::MatrixXd group_indicators(const std::vector<int>& group, int groups);

}  // namespace granum::study
