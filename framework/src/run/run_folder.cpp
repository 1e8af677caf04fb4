#include "run/run_folder.hpp"

#include <fmt/format.h>

#include "granum/diagnostics.hpp"

namespace granum::run {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& message) {
  throw ConfigError(SourceLocation{"cli", 0, 0}, "--output", message);
}

// What every run folder holds from its first moment (the resolved scenario) or its end (results.json, the log).
bool is_run_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "scenario.resolved.toml", ec) || fs::exists(dir / "results.json", ec) ||
         fs::exists(dir / "granum.log", ec);
}

}  // namespace

RunFolder RunFolder::plan(const fs::path& output, const std::string& scenario, bool force) {
  RunFolder f;
  f.dir_ = output.empty() ? fs::path("granum_run_" + fs::path(scenario).stem().string()) : output;
  std::error_code ec;
  if (fs::exists(f.dir_, ec) && !fs::is_directory(f.dir_, ec))
    refuse(fmt::format("'{}' exists and is not a folder", f.dir_.string()));
  if (fs::exists(f.dir_, ec) && !fs::is_empty(f.dir_, ec)) {
    if (!force)
      refuse(fmt::format("output folder '{}' is not empty; choose another with --output or overwrite with --force",
                         f.dir_.string()));
    // --force replaces a run folder as a whole (no stale pictures, frames or results beside the new run), and only
    // a run folder: a mistyped --output must not empty an unrelated one
    if (!is_run_folder(f.dir_))
      refuse(fmt::format("--force replaces Granum run folders only, and '{}' is not one (no scenario.resolved.toml, "
                         "results.json or granum.log); choose another --output",
                         f.dir_.string()));
    f.replace_ = true;
  }
  return f;
}

RunFolder RunFolder::existing(const fs::path& dir) {
  RunFolder f;
  f.dir_ = dir;
  return f;
}

void RunFolder::open() {
  std::error_code ec;
  const bool made = !fs::exists(dir_, ec);
  if (replace_)
    for (const auto& e : fs::directory_iterator(dir_)) fs::remove_all(e.path());
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw ConfigError(SourceLocation{"cli", 0, 0}, "--output",
                      fmt::format("cannot create the run folder '{}': {}", dir_.string(), ec.message()));
  owned_ = made || replace_;
}

void RunFolder::discard() noexcept {
  if (!owned_) return;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

}  // namespace granum::run
