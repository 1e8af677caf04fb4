#pragma once
// What `study posterior` (one measured condition) and `study joint` (several) compute, print and write the same
// way: the posterior, its identifiability report and the per-condition predictions; the text report of the three;
// their JSON fields; the samples CSV.
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granum/uncertainty/identifiability.hpp"
#include "granum/uncertainty/posterior.hpp"
#include "granum/uncertainty/posterior_report.hpp"

namespace granum::uncertainty::detail {

struct CalibrationOutcome {
  PosteriorResult post;
  IdentifiabilityReport identifiability;
  std::vector<ConditionPrediction> predictions;
};

// Samples the posterior, then the identifiability report (with `candidates`, `profile_points` per profile) and the
// predictions, all from the chain's seed.
CalibrationOutcome calibrate(const CalibrationProblem& pb, const PosteriorOptions& options,
                             const std::vector<CandidateExperiment>& candidates, int profile_points);

// The three reports, in that order.
void print_outcome(const CalibrationProblem& pb, const CalibrationOutcome& c, std::ostream& out);

// Adds "posterior", "identifiability", "predictions" and "seed" to j.
void add_outcome_json(nlohmann::json& j, const CalibrationProblem& pb, const CalibrationOutcome& c, std::uint64_t seed);

// Writes the samples CSV when `path` is not empty, and says so on out.
void write_samples(const std::string& path, const CalibrationProblem& pb, const CalibrationOutcome& c, std::ostream& out);

}  // namespace granum::uncertainty::detail
