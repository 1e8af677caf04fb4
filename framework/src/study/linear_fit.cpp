// Least squares by sequential (modified Gram-Schmidt style) rank detection, then a Cholesky solve of the
// normal equations over the kept columns. The columns are coded polynomials or centred extras of at most a few
// hundred rows, so the normal equations are well conditioned enough; aliasing is decided on the orthogonalised
// columns, which is what "is this column a combination of the earlier ones" means.
#include "granum/study/linear_fit.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

namespace granum::study {

double LinearFit::std_error(int column) const {
  if (column < 0 || column >= beta.size() || aliased[static_cast<std::size_t>(column)] || df() <= 0)
    return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(sigma2() * xtx_inverse(column, column));
}

LinearFit fit_linear(const Eigen::MatrixXd& x, const Eigen::VectorXd& z, double tolerance, bool covariance) {
  std::vector<int> rows(static_cast<std::size_t>(x.rows()));
  for (long i = 0; i < x.rows(); ++i) rows[static_cast<std::size_t>(i)] = static_cast<int>(i);
  return fit_linear_rows(x, z, rows, tolerance, covariance);
}

LinearFit fit_linear_rows(const Eigen::MatrixXd& x_all, const Eigen::VectorXd& z_all, const std::vector<int>& rows,
                          double tolerance, bool covariance) {
  if (z_all.size() != x_all.rows()) throw std::invalid_argument("fit_linear: X and z differ in rows");
  const long n = static_cast<long>(rows.size());
  const long p = x_all.cols();
  Eigen::MatrixXd x(n, p);
  Eigen::VectorXd z(n);
  for (long i = 0; i < n; ++i) {
    // A matrix without columns has no data to take a row of (Eigen's block of it points at null): the fit of no
    // columns is z itself.
    if (p > 0) x.row(i) = x_all.row(rows[static_cast<std::size_t>(i)]);
    z(i) = z_all(rows[static_cast<std::size_t>(i)]);
  }
  LinearFit f;
  f.n = static_cast<int>(n);
  f.beta = Eigen::VectorXd::Zero(p);
  f.aliased.assign(static_cast<std::size_t>(p), false);
  f.xtx_inverse = Eigen::MatrixXd::Zero(p, p);

  // Rank detection in column order: the first `nq` columns of q are the orthonormalised kept columns.
  std::vector<int> kept;
  Eigen::MatrixXd q(n, p);
  Eigen::VectorXd v(n);
  long nq = 0;
  for (long j = 0; j < p; ++j) {
    v = x.col(j);
    const double norm0 = v.norm();
    for (int pass = 0; pass < 2; ++pass)  // twice is enough (Kahan's "twice is enough" reorthogonalisation)
      for (long c = 0; c < nq; ++c) v -= q.col(c).dot(v) * q.col(c);
    const double norm = v.norm();
    if (!(norm0 > 0) || norm <= tolerance * norm0 * std::max(1.0, std::sqrt(static_cast<double>(n))) || nq >= n) {
      f.aliased[static_cast<std::size_t>(j)] = true;
      continue;
    }
    q.col(nq++) = v / norm;
    kept.push_back(static_cast<int>(j));
  }
  f.rank = static_cast<int>(kept.size());
  if (kept.empty()) {
    f.sse = z.squaredNorm();
    return f;
  }
  Eigen::MatrixXd xk(n, f.rank);
  for (int c = 0; c < f.rank; ++c) xk.col(c) = x.col(kept[static_cast<std::size_t>(c)]);
  // QR for the coefficients (accurate), normal-equation inverse for the covariance.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(xk);
  const Eigen::VectorXd b = qr.solve(z);
  for (int c = 0; c < f.rank; ++c) f.beta(kept[static_cast<std::size_t>(c)]) = b(c);
  if (covariance) {
    const Eigen::MatrixXd inv = (xk.transpose() * xk).ldlt().solve(Eigen::MatrixXd::Identity(f.rank, f.rank));
    for (int c = 0; c < f.rank; ++c)
      for (int d = 0; d < f.rank; ++d)
        f.xtx_inverse(kept[static_cast<std::size_t>(c)], kept[static_cast<std::size_t>(d)]) = inv(c, d);
  }
  f.sse = (z - xk * b).squaredNorm();
  return f;
}

Eigen::VectorXd leverages(const Eigen::MatrixXd& x, const LinearFit& fit) {
  Eigen::VectorXd h(x.rows());
  for (long i = 0; i < x.rows(); ++i) h(i) = x.row(i) * fit.xtx_inverse * x.row(i).transpose();
  return h;
}

Eigen::MatrixXd group_indicators(const std::vector<int>& group, int groups) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(static_cast<long>(group.size()), groups);
  for (std::size_t i = 0; i < group.size(); ++i) g(static_cast<long>(i), group[i]) = 1.0;
  return g;
}

}  // namespace granum::study
