#pragma once
// The calibration posteriors as `granum study posterior` and `granum study joint` run them: one measured
// condition against a fitted response surface (with its identifiability report, candidate experiments and
// solution band), or one likelihood over the conditions of a joint file (with the sequential comparison); each
// printed, and written as JSON, posterior draws (CSV) and an SVG.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "granum/uncertainty/posterior.hpp"

namespace granum::uncertainty {

// Sampler settings a caller may override; the rest are the workflow's defaults.
struct ChainRequest {
  std::optional<int> chains, iterations, thin;
  std::optional<std::uint64_t> seed;
};

struct ParameterRange {
  std::string name;
  double lower = 0, upper = 0;
};

struct ParameterPrior {
  std::string name;
  PriorKind kind = PriorKind::Uniform;
  double mean = 0, sd = 0;  // PriorKind::Normal
};

// An extra response that could be measured next: its fit, measurement sd and replicates.
struct CandidateRequest {
  std::string name, fit;
  double noise_sd = 0;
  int replicates = 1;
};

struct PosteriorRequest {
  std::string fit;                                          // FIT.json: the surrogate
  std::string data, response;                               // the measured CSV and its column
  std::vector<std::pair<std::string, std::string>> where;   // the rows of the condition (column = value)
  std::vector<ParameterRange> ranges;                       // default: the design's range
  std::vector<ParameterPrior> priors;                       // default: uniform over the range
  std::vector<std::pair<std::string, double>> fixed;        // factors held at a value (not calibrated)
  std::optional<std::pair<std::string, std::string>> axes;  // parameters of the HDR and the plot
  ChainRequest chain;                                       // default 4 chains x 50000 iterations
  std::vector<CandidateRequest> candidates;
  std::string json, svg, samples;                           // outputs, "" for none
};

struct JointRequest {
  std::string spec;    // the joint file (TOML, docs/uncertainty.md)
  ChainRequest chain;  // default 4 chains x 100000 iterations
  std::string json, svg, samples;
};

// Bad input throws std::invalid_argument (or io::CsvError / ConfigError at its position).
void run_posterior(const PosteriorRequest& request, std::ostream& out);
void run_joint(const JointRequest& request, std::ostream& out);

// The range and prior overrides applied to a problem's parameters; throws when one names no parameter.
void apply_ranges_and_priors(CalibrationProblem& problem, const std::vector<ParameterRange>& ranges,
                             const std::vector<ParameterPrior>& priors);
// The sampler options of a request over `problem`; throws for too few chains or iterations.
PosteriorOptions posterior_options(const ChainRequest& chain, int default_iterations, const CalibrationProblem& problem,
                                   const std::optional<std::pair<std::string, std::string>>& axes = std::nullopt);

}  // namespace granum::uncertainty
