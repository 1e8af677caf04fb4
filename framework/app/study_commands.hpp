#pragma once
// The `granum study` subcommands behind cmd_study (cmd_study.cpp): each reads its arguments (after the
// subcommand word) into the library's request and runs it, throwing ArgumentError for bad arguments.
#include <map>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "granum/uncertainty/posterior_workflow.hpp"

namespace granum::cli {

int study_fit(const std::vector<std::string>& args);
int study_anova(const std::vector<std::string>& args);
int study_optimize(const std::vector<std::string>& args);
int study_posterior(const std::vector<std::string>& args);
int study_joint(const std::vector<std::string>& args);

// Usage text of every study subcommand.
const char* study_usage();

// The input file, the one positional every study subcommand takes.
std::string study_input(const Arguments& a);
// The keys of a NAME=VALUE option (--predict, --range, ...) must be factors: ArgumentError "--OPTION: 'K' is not
// one of the factors".
void check_factor_keys(const std::map<std::string, std::string>& m, const std::vector<std::string>& factors,
                       const std::string& option);
// --chains, --iterations, --thin, --seed of `posterior` and `joint`.
uncertainty::ChainRequest chain_request(const Arguments& a);

}  // namespace granum::cli
