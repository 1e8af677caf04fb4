#pragma once
// Shared pieces of the `granum` command line: exit codes, logger, where plugins and share/ are found.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "granum/scenario/runtime.hpp"

namespace granum::cli {

enum Exit : int { kOk = 0, kFailure = 1, kBadInput = 2, kRuntimeFailure = 3 };

struct Args {
  std::vector<std::string> items;
  std::size_t pos = 0;
  bool done() const { return pos >= items.size(); }
  const std::string& peek() const { return items[pos]; }
  std::string next() { return items[pos++]; }
};

std::shared_ptr<spdlog::logger> make_logger(const std::string& level);
// Plugin dirs: next to the executable (build tree), then the install dir. Share: build tree or install.
std::unique_ptr<Runtime> make_runtime();
std::filesystem::path share_dir();

int cmd_plugins(Args& a);
int cmd_run(Args& a, bool check_only, spdlog::logger& log);
int cmd_study_run(Args& a);

}  // namespace granum::cli
