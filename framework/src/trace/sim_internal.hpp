#pragma once
// Private declarations of the simulation-backed trace: the linearised model around the start point and the runs
// that feed it. See docs/trace.md ("Simulation-backed trace") for the formulas.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/trace/simulation_trace.hpp"

namespace granum::trace::sim {

// Measured data, one entry per measured condition (order of first appearance in the CSV).
struct Measured {
  std::vector<std::map<std::string, std::string>> values;  // column -> value
  std::vector<std::vector<double>> y;                      // observations
};
Measured read_measured(const SimTraceSpec& spec);

// The linearised model on condition means:  pred_c = m0_c + sum_k D_ck beta_k, where column k is a secant
// (m_k - m0) / step_k through runs. Weights 1 / (s2e / n_c + s2m / R): the noise of a measured mean and of the
// start point's run mean (the same for every model compared; docs/trace.md says why).
struct Problem {
  Eigen::VectorXd ybar, n;   // measured condition means and replicate counts
  Eigen::VectorXd m0;        // simulated means at the start point (measured conditions)
  double s2e = 0, dfe = 0;   // pure error of the measurements
  double s2m = 0, dfm = 0;   // run-to-run noise of the simulations (pooled over every condition and variant)
  int R = 1;                 // runs per mean
  int nobs = 0;
  std::vector<std::vector<double>> obs;
};

// The columns of a linearised model with the range of each coefficient (in the column's units: a parameter's
// low/high minus its start, a candidate's low/high minus its off value).
struct Columns {
  Eigen::MatrixXd D;
  Eigen::VectorXd lo, hi;
};

struct Fit {
  bool ok = false;
  std::vector<bool> at_bound;           // coefficients fixed at a bound of their range
  Eigen::VectorXd beta, se, pred, var;  // var: variance of (ybar - pred) per condition
  Eigen::MatrixXd cov;
  double chi2 = 0, df2 = 0;             // df2: Satterthwaite degrees of freedom of the variance estimate
};

// Weighted least squares of ybar - m0 on the columns, over the conditions where use[c], each coefficient kept in
// its range (a coefficient at a bound has se 0 and at_bound set).
Fit fit(const Problem& p, const Columns& X, const std::vector<bool>& use);
// Lack of fit of a fit with q columns against measurement + simulation noise.
SimResidualTest residual_test(const Problem& p, const Fit& f, int q, double alpha, const std::string& basis);
// In-sample and leave-one-condition-out errors of a linearised model.
SimError linearised_error(const Problem& p, const Columns& X, const Fit& f);
// Errors of simulated predictions (the confirmation runs), LOO taken from the linearised model.
SimError simulated_error(const Problem& p, const Eigen::VectorXd& sim, const SimError& linearised);
// The residual test of simulated predictions (q parameters were fitted to the same data).
SimResidualTest simulated_residual_test(const Problem& p, const Eigen::VectorXd& sim, int q, double alpha);

// Variance of (ybar_c - pred_c) at the start point: the measured mean's and the start point's run mean's
// (s2e / n_c + s2m / R). Its inverse weights every fit and every weighted inner product.
Eigen::VectorXd residual_variance(const Problem& p);

// Weighted inner products over the measured conditions.
double wdot(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w);
// a with its weighted projection on the columns of J removed.
Eigen::VectorXd project_out(const Eigen::VectorXd& a, const Eigen::MatrixXd& J, const Eigen::VectorXd& w);

}  // namespace granum::trace::sim
