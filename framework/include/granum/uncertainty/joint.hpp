#pragma once
// Joint calibration across measured conditions: one likelihood over every condition (each with its own
// replicate noise and surrogate), shared and per-condition parameters, compared with the sequential procedure
// (calibrate one group of parameters on one condition, freeze them, go on). File format: docs/uncertainty.md.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/params.hpp"
#include "granum/uncertainty/posterior_model.hpp"

namespace granum::uncertainty {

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

// Reads a joint specification (TOML), validated against the schemas below (ConfigError: every error of a table at
// file:line:column, an unknown key with "did you mean"); what the schemas cannot say (a surrogate that exists, a
// parameter that is declared) is checked after them (std::invalid_argument "file:line:column: error: ...").
JointSpec read_joint_spec(const std::string& path);
// The file's top level, one [parameters.NAME] table, one [conditions.NAME] (or, sequential = true,
// [sequential.NAME]) table: validation, `granum plugins show joint-file` and the reference manual.
const ParamSchema& joint_file_schema();
const ParamSchema& joint_parameter_schema();
const ParamSchema& joint_condition_schema(bool sequential);

struct SequentialResult {
  Eigen::VectorXd point;                     // every parameter
  std::vector<std::string> source;           // per parameter: the step that set it ("declared" / "fitted")
};
// Steps in file order: each sets the parameters of its condition not set before (the declared point, else the
// maximum of the step's likelihood with the earlier parameters frozen, from the box centre). Parameters no step
// touches stay at their box centre.
SequentialResult sequential_estimate(const JointSpec& spec);

}  // namespace granum::uncertainty
