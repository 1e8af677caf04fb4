#pragma once
// Runs of the simulation-backed trace (sim_runs.cpp): overrides per condition and variant, means over seeds.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trace/sim_internal.hpp"

namespace granum::trace::sim {

// One model variant: the declared parameters at some values, and a candidate at some strength (or off).
struct RunVariant {
  std::string label;              // "start", "step A", "candidate y_friction", "calibrated", …
  std::vector<std::string> sets;  // its overrides (parameters and candidate)
};

// Pooled run-to-run scatter: sum of squares about each (condition, variant) mean and its degrees of freedom.
struct Noise {
  double ss = 0, df = 0;
};

std::string condition_label(const std::map<std::string, std::string>& values);
std::vector<std::string> condition_sets(const SimTraceSpec& spec, const std::map<std::string, std::string>& values);
std::string number_set(const std::string& key, double value);

class Runner {
 public:
  Runner(const SimTraceSpec& spec, const SimTraceOptions& options);
  // Runs (or reuses) spec.replicates seeds of every variant at every condition; mean per (condition, variant).
  // Throws SimulationError when any run failed, listing the first few with their logs.
  Eigen::MatrixXd means(const std::vector<std::vector<std::string>>& conditions, const std::vector<RunVariant>& variants,
                        Noise* noise);
  int total() const { return total_; }
  int now() const { return now_; }
  int reused() const { return reused_; }
  int failed() const { return failed_; }

 private:
  void write_manifest() const;
  const SimTraceSpec& spec_;
  const SimTraceOptions& options_;
  std::map<std::string, std::string> manifest_;
  int total_ = 0, now_ = 0, reused_ = 0, failed_ = 0;
};

}  // namespace granum::trace::sim
