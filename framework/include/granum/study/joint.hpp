#pragma once
// Joint calibration across measured conditions: one likelihood over every condition (each with its own
// replicate noise and surrogate), shared and per-condition parameters, compared with the sequential procedure
// (calibrate one group of parameters on one condition, freeze them, go on). File format: docs/uncertainty.md.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/study/posterior_model.hpp"

namespace granum::study {

// One step of the sequential procedure: a pooled condition and the point chosen for its new parameters.
struct SequentialStep {
  std::string name;
  LikelihoodTerm term;                       // the step's (pooled) condition
  std::map<std::string, double> point;       // declared point (e.g. the published optimum); empty = fitted
};

struct JointSpec {
  std::string path;
  CalibrationProblem problem;
  std::vector<SequentialStep> sequential;
  std::vector<std::string> axes;             // HDR / plot axes (two parameter names)
};

// Reads a joint specification (TOML). Errors: "file:line:column: error: ..." (std::invalid_argument).
JointSpec read_joint_spec(const std::string& path);

struct SequentialResult {
  Eigen::VectorXd point;                     // every parameter
  std::vector<std::string> source;           // per parameter: the step that set it ("declared" / "fitted")
};
// Steps in file order: each sets the parameters of its condition not set before (the declared point, else the
// maximum of the step's likelihood with the earlier parameters frozen, from the box centre). Parameters no step
// touches stay at their box centre.
SequentialResult sequential_estimate(const JointSpec& spec);

}  // namespace granum::study
