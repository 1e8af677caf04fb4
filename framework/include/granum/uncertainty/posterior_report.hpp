#pragma once
// Text, JSON, CSV and SVG forms of a posterior, its identifiability report and solution band
// (`granum study posterior` and `granum study joint`).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granum/uncertainty/identifiability.hpp"
#include "granum/uncertainty/posterior.hpp"

namespace granum::uncertainty {

// Posterior predictive of one condition: the surrogate mean at the posterior draws plus its prediction error.
struct ConditionPrediction {
  std::string name;
  double measured_mean = 0, measured_low = 0, measured_high = 0;  // t interval of the measured mean
  int replicates = 0;
  double mean = 0, low = 0, high = 0;  // predicted true mean response: central interval at the level
  double p_value = 1;                  // two-sided posterior predictive p of the measured mean
};
std::vector<ConditionPrediction> condition_predictions(const CalibrationProblem& problem, const PosteriorResult& post,
                                                       std::uint64_t seed);

std::string format_posterior_report(const CalibrationProblem& problem, const PosteriorResult& post);
std::string format_identifiability_report(const CalibrationProblem& problem, const IdentifiabilityReport& rep);
std::string format_predictions(const std::vector<ConditionPrediction>& p, double level);

nlohmann::json posterior_to_json(const CalibrationProblem& problem, const PosteriorResult& post);
nlohmann::json identifiability_to_json(const CalibrationProblem& problem, const IdentifiabilityReport& rep);
nlohmann::json band_to_json(const CalibrationProblem& problem, const SolutionBand& band);
nlohmann::json predictions_to_json(const std::vector<ConditionPrediction>& p);

// chain, draw, one column per parameter, log_posterior.
std::string samples_csv(const CalibrationProblem& problem, const PosteriorResult& post);

// The response-surface contour of `surrogate` over the HDR axes (other factors at `base`), with the HDR contour
// (blue), the solution band's iso-line (red) and its 95 % edges (dashed), and the MAP (cross).
std::string posterior_svg(const CalibrationProblem& problem, const PosteriorResult& post, const LikelihoodTerm& term,
                          const SolutionBand* band);

}  // namespace granum::uncertainty
