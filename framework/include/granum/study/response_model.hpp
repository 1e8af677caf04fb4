#pragma once
// A fitted polynomial response model: what prediction and optimisation need, and what a fit JSON stores.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "granum/study/coding.hpp"
#include "granum/study/model_terms.hpp"

namespace granum::study {

struct ResponseModel {
  std::string response;                 // name of the response (column name or label)
  std::vector<std::string> factors;     // factor names, in column order
  std::vector<FactorCoding> coding;     // one per factor
  std::vector<Term> terms;              // model terms, intercept first
  Eigen::VectorXd coefficients;         // per term, coded units; 0 for aliased terms (they are not estimated)
  std::vector<bool> aliased;            // per term

  int k() const { return static_cast<int>(factors.size()); }
  Eigen::VectorXd to_coded(const Eigen::VectorXd& actual) const;
  // The same into `coded` (resized; no allocation when it has the size already): for loops that evaluate often.
  void to_coded_into(const Eigen::VectorXd& actual, Eigen::VectorXd& coded) const;
  Eigen::VectorXd to_actual(const Eigen::VectorXd& coded) const;
  double predict_coded(const Eigen::VectorXd& coded) const;
  double predict(const Eigen::VectorXd& actual) const { return predict_coded(to_coded(actual)); }
  // Gradient with respect to the actual factor values (analytic: the model is a polynomial).
  Eigen::VectorXd gradient(const Eigen::VectorXd& actual) const;
  // The equation in actual units: the coded polynomial with x_coded = (x - c)/h expanded, monomials merged,
  // in display order. Coefficients smaller than 1e-12 times the largest are dropped (they are rounding noise).
  std::vector<std::pair<Term, double>> actual_equation() const;
};

// Row of the model matrix for one point in coded units: the value of every term.
Eigen::RowVectorXd model_row(const std::vector<Term>& terms, const Eigen::VectorXd& coded);
// The same into `row` (resized; no allocation when it has the size already).
void model_row_into(const std::vector<Term>& terms, const Eigen::VectorXd& coded, Eigen::RowVectorXd& row);
// Model matrix (n × terms) of coded points (n × k).
Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& coded);

}  // namespace granum::study
