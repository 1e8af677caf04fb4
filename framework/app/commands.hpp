#pragma once
// The subcommands of `granum`, each given its arguments after the command word(s), and the exit codes they
// return. The statistics commands (study, trace) depend on the statistics modules alone, so their unit tests
// link them without the engine.
#include <string>
#include <vector>

namespace spdlog {
class logger;
}

namespace granum::cli {

enum Exit : int { kOk = 0, kFailure = 1, kBadInput = 2, kRuntimeFailure = 3 };

int cmd_plugins(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args, bool check_only, spdlog::logger& log);
int cmd_study_run(const std::vector<std::string>& args);
// `granum study fit|anova|optimize|posterior|joint ...`: args[0] is the subcommand.
int cmd_study(const std::vector<std::string>& args);
// `granum trace ...`: bad input returns kBadInput with the message on stderr, failed runs kRuntimeFailure.
int cmd_trace(const std::vector<std::string>& args);

}  // namespace granum::cli
