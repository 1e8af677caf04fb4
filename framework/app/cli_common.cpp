#include "cli_common.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

namespace granum::cli {

namespace fs = std::filesystem;

namespace {
fs::path exe_dir() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(".") : p.parent_path();
}
}  // namespace

std::shared_ptr<spdlog::logger> make_logger(const std::string& level) {
  auto log = std::make_shared<spdlog::logger>("granum", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  log->set_pattern("[%H:%M:%S] %^%l%$: %v");
  log->set_level(spdlog::level::from_str(level));
  return log;
}

std::unique_ptr<Runtime> make_runtime() {
  std::vector<fs::path> dirs;
  // Build tree: bin/granum next to plugins/; install: bin/granum and lib/granum/plugins.
  const fs::path build_plugins = exe_dir().parent_path() / "plugins";
  std::error_code ec;
  if (fs::is_directory(build_plugins, ec)) dirs.push_back(build_plugins);
  const fs::path installed = exe_dir().parent_path() / "lib" / "granum" / "plugins";
  if (fs::is_directory(installed, ec)) dirs.push_back(installed);
  dirs.push_back(GRANUM_INSTALL_PLUGIN_DIR);
  auto rt = std::make_unique<Runtime>(dirs);
  rt->share_dir = share_dir();
  rt->loader().isa();  // a bad $GRANUM_ISA stops every command here (PluginError, exit 2), not as a missing plugin
  return rt;
}

fs::path share_dir() {
  std::error_code ec;
  const fs::path installed = exe_dir().parent_path() / "share" / "granum";
  if (fs::is_directory(installed, ec)) return installed;
  if (fs::is_directory(GRANUM_SOURCE_SHARE_DIR, ec)) return GRANUM_SOURCE_SHARE_DIR;
  return GRANUM_INSTALL_SHARE_DIR;
}

}  // namespace granum::cli
