#pragma once
// The probability model of a surrogate-backed calibration (docs/uncertainty.md): parameters with a prior, and
// likelihood terms, each a measured condition (replicate mean and spread) compared with a fitted response
// surface whose own prediction error is part of the noise.
//
// Likelihood of one term (theta = parameters, f = surrogate, ybar, s, n = measured mean, sd, replicates):
//   ybar - f(theta) ~ scale * t_nu,   scale^2 = s^2/n + v(theta),   v(theta) = s_fit^2 x0' (X'X)^-1 x0
// s^2/n with n - 1 df is the Student-t marginal of a normal mean with unknown sigma under the reference prior
// p(mu, sigma) ∝ 1/sigma; v(theta) (df of the fit's residual) is the surrogate's prediction variance at theta.
// The two are combined with the Welch-Satterthwaite effective df.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "granum/study/response_model.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::uncertainty {

// A fitted response surface with its prediction variance.
struct Surrogate {
  study::ResponseModel model;
  std::vector<int> estimated;   // indices of the estimated (non-aliased) terms
  Eigen::MatrixXd xtx_inv;      // (X'X)^-1 over the estimated terms, coded units; empty = exact function
  double s2 = 0.0;              // residual mean square of the fit
  double df = std::numeric_limits<double>::infinity();  // residual df of the fit
  std::string name;             // label in reports (response name or file)

  double predict(const Eigen::VectorXd& actual) const { return model.predict(actual); }
  // s^2 x0'(X'X)^-1 x0: variance of the fitted mean at a point (0 for an exact function).
  double variance(const Eigen::VectorXd& actual) const;
};

Surrogate surrogate_from_fit(const study::ResponseSurfaceFit& fit);
// From `granum study fit --json` output: (X'X)^-1 is recomputed from the design points in "diagnostics" and the
// residual variance from "std_dev". Throws std::invalid_argument naming the missing key.
Surrogate surrogate_from_json(const nlohmann::json& j);
// A known function without prediction error (synthetic problems, tests).
Surrogate exact_surrogate(const study::ResponseModel& model);

// Measured replicates of one condition, summarised.
struct Observation {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample sd (n - 1) of the replicates, or the declared sd when known_sd
  bool known_sd = false;  // sd declared (normal likelihood), not estimated (Student-t)
  double var_of_mean() const { return sd * sd / n; }
  double df() const { return known_sd ? std::numeric_limits<double>::infinity() : n - 1.0; }
};
// Throws std::invalid_argument for fewer than 2 values (the spread cannot be estimated) or non-finite values.
Observation observation_from_values(const std::vector<double>& y);

enum class PriorKind { Uniform, Normal };

// A calibrated parameter: a box [lower, upper] and a prior on it (uniform, or normal truncated to the box).
struct Parameter {
  std::string name;
  double lower = 0.0, upper = 1.0;
  PriorKind prior = PriorKind::Uniform;
  double mean = 0.0, sd = 1.0;  // normal prior
  double prior_sd() const;       // sd of the (truncated) prior
  double log_prior(double x) const;  // up to a constant; -inf outside the box
};

// One measured condition: which surrogate, how its factors map to parameters, and the data.
struct LikelihoodTerm {
  std::string name;
  std::shared_ptr<const Surrogate> surrogate;
  std::vector<int> parameter;  // per surrogate factor: index into the parameters, or -1 = fixed
  std::vector<double> fixed;   // per surrogate factor: value when parameter[f] == -1
  Observation data;

  Eigen::VectorXd factors(const Eigen::VectorXd& theta) const;
  double predict(const Eigen::VectorXd& theta) const { return surrogate->predict(factors(theta)); }
  // Total noise of ybar - f(theta): scale and effective df.
  void noise(const Eigen::VectorXd& theta, double& scale, double& df) const;
  double log_likelihood(const Eigen::VectorXd& theta) const;
};

struct CalibrationProblem {
  std::vector<Parameter> parameters;
  std::vector<LikelihoodTerm> terms;

  int dims() const { return static_cast<int>(parameters.size()); }
  std::vector<std::string> names() const;
  int index_of(const std::string& name) const;  // -1 when absent
  bool in_box(const Eigen::VectorXd& theta) const;
  double log_prior(const Eigen::VectorXd& theta) const;
  double log_likelihood(const Eigen::VectorXd& theta) const;
  double log_posterior(const Eigen::VectorXd& theta) const;
  Eigen::VectorXd lower() const;
  Eigen::VectorXd upper() const;
  Eigen::VectorXd prior_sds() const;
  // Term whose surrogate factors are matched to parameters by name; factors not among the parameters are held
  // at `fixed_by_name` or, failing that, at their coding centre. Throws std::invalid_argument when no factor maps.
  LikelihoodTerm make_term(const std::string& name, std::shared_ptr<const Surrogate> s, const Observation& data,
                           const std::vector<std::pair<std::string, std::string>>& factor_to_parameter = {},
                           const std::vector<std::pair<std::string, double>>& fixed_by_name = {}) const;
};

// log density of a Student-t with df (infinite df: normal) at z, location 0 and the given scale.
double log_student_t(double x, double scale, double df);

}  // namespace granum::uncertainty
