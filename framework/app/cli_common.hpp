#pragma once
// Shared pieces of the `granum` commands that run scenarios: logger, where plugins and share/ are found.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "granum/scenario/runtime.hpp"

namespace granum::cli {

std::shared_ptr<spdlog::logger> make_logger(const std::string& level);
// Plugin dirs: next to the executable (build tree), then the install dir. Share: build tree or install.
std::unique_ptr<Runtime> make_runtime();
std::filesystem::path share_dir();

}  // namespace granum::cli
