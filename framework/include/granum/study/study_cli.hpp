#pragma once
// `granum study fit|anova|optimize ...`: analysis of calibration tables from the command line.
#include <string>
#include <vector>

namespace granum::study {

// args exclude the program name and the word "study": args[0] is "fit", "anova" or "optimize".
// Prints a readable report to stdout; errors ("file:line:column: error: ..." or usage) to stderr.
// Returns 0 on success, 2 on bad input.
int run_study_cli(const std::vector<std::string>& args);

// Usage text of the study subcommands.
const char* study_usage();

}  // namespace granum::study
