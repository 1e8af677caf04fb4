#pragma once
// Identifiability report of a calibration posterior: which parameters the data determine, which combination
// they determine, and which declared extra experiment would separate the rest (docs/uncertainty.md).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/uncertainty/posterior.hpp"

namespace granum::uncertainty {

struct ProfileLikelihood {
  std::vector<double> values;   // parameter values (grid over the prior box)
  std::vector<double> deviance; // 2 (l_max - l_profile), >= 0
  double threshold = 0;         // chi2_1 quantile at the level (3.84 for 95 %)
  double low = 0, high = 0;     // the profile-likelihood interval {deviance <= threshold}
  bool bounded_below = false;   // the deviance exceeds the threshold below the interval (inside the box)
  bool bounded_above = false;
  std::string verdict;          // "identified", "bounded below only", "bounded above only", "flat: not identified"
};

struct ParameterIdentifiability {
  std::string name;
  double sd_ratio = 0;          // posterior sd / prior sd
  double sensitivity = 0;       // at the MAP: ||d f / d theta_j|| * prior sd / noise, over all conditions
  double sensitivity_ratio = 0; // sensitivity / the largest sensitivity of any parameter
  ProfileLikelihood profile;
  bool identified = false;      // the profile is bounded on both sides
};

struct CandidateExperiment {
  std::string name;
  std::shared_ptr<const Surrogate> surrogate;
  std::vector<int> parameter;   // as LikelihoodTerm
  std::vector<double> fixed;
  double noise_sd = 1;          // declared measurement sd of one replicate
  int replicates = 1;
};

struct CandidateShrink {
  std::string name;
  std::vector<double> sd_shrink;  // per parameter: expected posterior sd after / before
  std::vector<double> sd_ratio;   // per parameter: expected posterior sd after / prior sd
  double volume_shrink = 1;       // expected (det Cov after / det Cov before)^(1/2d): geometric mean shrink
  double min_weight_ess = 0;      // smallest importance-sampling ESS over the simulated outcomes
};

struct IdentifiabilityReport {
  std::vector<ParameterIdentifiability> parameters;
  Eigen::VectorXd fisher_eigenvalues;   // of the Fisher information in prior-sd units, descending
  Eigen::MatrixXd fisher_eigenvectors;  // columns, in prior-sd units
  Eigen::VectorXd identified_combination;  // top Fisher eigenvector, in prior-sd units (unit length)
  Eigen::VectorXd ridge_direction;      // largest-variance direction of the posterior, in prior-sd units
  double ridge_variance_fraction = 0;   // share of the (prior-scaled) posterior variance along the ridge
  std::vector<CandidateShrink> candidates;  // in the order declared
  int best_candidate = -1;              // index of the separating experiment, -1 = none declared
};

struct IdentifiabilityOptions {
  int profile_points = 41;
  double level = 0.95;
  int outcomes = 60;        // simulated outcomes per candidate
  int reweight_draws = 3000;
  std::uint64_t seed = 1;
};

IdentifiabilityReport identifiability_report(const CalibrationProblem& problem, const PosteriorResult& posterior,
                                             const std::vector<CandidateExperiment>& candidates,
                                             const IdentifiabilityOptions& options = {});

// A human-readable combination "0.998 A + 0.06 B" of prior-sd-scaled coefficients.
std::string combination_text(const Eigen::VectorXd& v, const std::vector<std::string>& names);

}  // namespace granum::uncertainty
