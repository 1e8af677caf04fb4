// The calibration outcome the posterior and joint workflows share: sample, identifiability, predictions and
// their report, JSON and samples CSV.
#include "uncertainty/calibration_outcome.hpp"

#include "granum/core/atomic_file.hpp"

namespace granum::uncertainty::detail {

CalibrationOutcome calibrate(const CalibrationProblem& pb, const PosteriorOptions& options,
                             const std::vector<CandidateExperiment>& candidates, int profile_points) {
  CalibrationOutcome c;
  c.post = sample_posterior(pb, options);
  IdentifiabilityOptions io;
  io.seed = options.mcmc.seed;
  if (profile_points > 0) io.profile_points = profile_points;
  c.identifiability = identifiability_report(pb, c.post, candidates, io);
  c.predictions = condition_predictions(pb, c.post, options.mcmc.seed);
  return c;
}

void print_outcome(const CalibrationProblem& pb, const CalibrationOutcome& c, std::ostream& out) {
  out << format_posterior_report(pb, c.post) << "\n" << format_identifiability_report(pb, c.identifiability) << "\n"
      << format_predictions(c.predictions, c.post.level);
}

void add_outcome_json(nlohmann::json& j, const CalibrationProblem& pb, const CalibrationOutcome& c, std::uint64_t seed) {
  j["posterior"] = posterior_to_json(pb, c.post);
  j["identifiability"] = identifiability_to_json(pb, c.identifiability);
  j["predictions"] = predictions_to_json(c.predictions);
  j["seed"] = seed;
}

void write_samples(const std::string& path, const CalibrationProblem& pb, const CalibrationOutcome& c, std::ostream& out) {
  if (path.empty()) return;
  granum::write_output_file(path, samples_csv(pb, c.post));
  out << "wrote " << path << "\n";
}

}  // namespace granum::uncertainty::detail
