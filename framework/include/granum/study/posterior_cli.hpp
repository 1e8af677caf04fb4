#pragma once
// `granum study posterior ...` and `granum study joint ...` (called from study_cli.cpp). Both print a report and
// return 0, or throw std::invalid_argument / std::runtime_error for bad input (reported by run_study_cli, exit 2).
#include <string>
#include <vector>

namespace granum::study {

// args[0] is "posterior" / "joint".
int run_posterior_cli(const std::vector<std::string>& args);
int run_joint_cli(const std::vector<std::string>& args);
const char* posterior_usage();

}  // namespace granum::study
