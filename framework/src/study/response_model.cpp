// Evaluation of polynomial response models and their conversion from coded to actual units.
#include "granum/study/response_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace granum::study {

namespace {
double ipow(double x, int p) {
  double r = 1.0;
  for (int i = 0; i < p; ++i) r *= x;
  return r;
}
double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}
}  // namespace

void model_row_into(const std::vector<Term>& terms, const Eigen::VectorXd& coded, Eigen::RowVectorXd& row) {
  row.resize(static_cast<long>(terms.size()));
  for (std::size_t t = 0; t < terms.size(); ++t) {
    double v = 1.0;
    for (std::size_t j = 0; j < terms[t].powers.size(); ++j) v *= ipow(coded(static_cast<long>(j)), terms[t].powers[j]);
    row(static_cast<long>(t)) = v;
  }
}

Eigen::RowVectorXd model_row(const std::vector<Term>& terms, const Eigen::VectorXd& coded) {
  Eigen::RowVectorXd row;
  model_row_into(terms, coded, row);
  return row;
}

Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& coded) {
  Eigen::MatrixXd m(coded.rows(), static_cast<long>(terms.size()));
  for (long i = 0; i < coded.rows(); ++i) m.row(i) = model_row(terms, coded.row(i).transpose());
  return m;
}

void ResponseModel::to_coded_into(const Eigen::VectorXd& actual, Eigen::VectorXd& coded) const {
  coded.resize(actual.size());
  for (long j = 0; j < actual.size(); ++j) coded(j) = coding[static_cast<std::size_t>(j)].code(actual(j));
}

Eigen::VectorXd ResponseModel::to_coded(const Eigen::VectorXd& actual) const {
  Eigen::VectorXd c;
  to_coded_into(actual, c);
  return c;
}

Eigen::VectorXd ResponseModel::to_actual(const Eigen::VectorXd& coded) const {
  Eigen::VectorXd a(coded.size());
  for (long j = 0; j < coded.size(); ++j) a(j) = coding[static_cast<std::size_t>(j)].decode(coded(j));
  return a;
}

double ResponseModel::predict_coded(const Eigen::VectorXd& coded) const {
  return model_row(terms, coded).dot(coefficients);
}

Eigen::VectorXd ResponseModel::gradient(const Eigen::VectorXd& actual) const {
  const Eigen::VectorXd c = to_coded(actual);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(c.size());
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const double b = coefficients(static_cast<long>(t));
    if (b == 0.0) continue;
    for (std::size_t j = 0; j < terms[t].powers.size(); ++j) {
      const int pj = terms[t].powers[j];
      if (pj == 0) continue;
      double v = b * pj * ipow(c(static_cast<long>(j)), pj - 1);
      for (std::size_t l = 0; l < terms[t].powers.size(); ++l)
        if (l != j) v *= ipow(c(static_cast<long>(l)), terms[t].powers[l]);
      g(static_cast<long>(j)) += v / coding[j].half_range();  // chain rule: d coded / d actual = 1/h
    }
  }
  return g;
}

std::vector<std::pair<Term, double>> ResponseModel::actual_equation() const {
  // coded_j = a_j x_j + b_j with a_j = 1/h_j, b_j = -c_j/h_j; (a x + b)^p = sum_i C(p,i) a^i x^i b^(p-i).
  const int nk = k();
  std::map<std::vector<int>, double> poly;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const double coef = coefficients(static_cast<long>(t));
    if (coef == 0.0) continue;
    std::map<std::vector<int>, double> cur{{std::vector<int>(nk, 0), coef}};
    for (int j = 0; j < nk; ++j) {
      const int p = terms[t].powers[j];
      if (p == 0) continue;
      const double a = 1.0 / coding[j].half_range(), b = -coding[j].center() / coding[j].half_range();
      std::map<std::vector<int>, double> next;
      for (const auto& [pw, v] : cur)
        for (int i = 0; i <= p; ++i) {
          auto q = pw;
          q[j] += i;
          next[q] += v * binomial(p, i) * ipow(a, i) * ipow(b, p - i);
        }
      cur = std::move(next);
    }
    for (const auto& [pw, v] : cur) poly[pw] += v;
  }
  double largest = 0.0;
  for (const auto& [pw, v] : poly) largest = std::max(largest, std::abs(v));
  std::vector<std::pair<Term, double>> out;
  for (const auto& [pw, v] : poly)
    if (std::abs(v) > 1e-12 * largest) out.emplace_back(Term{pw}, v);
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return term_order_less(x.first, y.first); });
  return out;
}

}  // namespace granum::study
