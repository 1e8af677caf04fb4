// libFuzzer target for the scenario loader: TOML text -> load_scenario() (parse, overrides, validation of every
// section against the core and plugin schemas, contact models built) -> resolved_toml(). With GRANUM_FUZZ_BUILD=1
// in the environment, build_scenario() runs too (every plugin factory; slower, and it reads the files a scenario
// names).
//
// Contract checked: bad input is refused with ConfigError (or PluginError for a plugin library); every diagnostic
// has a message. Any other exception, a sanitizer report, a hang or an out-of-memory is a finding.
//
// Inputs that would make the loader touch the machine rather than the text are skipped (return 0 before loading):
// a top-level `extends` (opens another file: /dev/zero would hang, by design of the fuzzer, not of Granum) and a
// `[plugins]` table (dlopens libraries from arbitrary folders). Both code paths are covered by the test suite.
#include <unistd.h>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "granum/scenario/builder.hpp"
#include "granum/scenario/runtime.hpp"
#include "granum/scenario/scenario.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& work_file() {
  static const fs::path f = [] {
    const fs::path d = fs::temp_directory_path() / ("granum_fuzz_scenario_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d / "scenario.toml";
  }();
  return f;
}

bool touches_machine(std::string_view text) {
  try {
    const toml::table t = toml::parse(text, std::string_view("fuzz.toml"));
    return t.contains("extends") || t.contains("plugins");
  } catch (const toml::parse_error&) {
    return false;  // the loader reports the syntax error: worth running
  }
}

void check_diagnostics(const granum::Diagnostics& d) {
  if (d.empty()) {
    std::fprintf(stderr, "fuzz_scenario: ConfigError without diagnostics\n");
    std::abort();
  }
  for (const auto& x : d.items()) {
    if (x.message.empty()) {
      std::fprintf(stderr, "fuzz_scenario: diagnostic without message at %s\n", x.where.str().c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (touches_machine(text)) return 0;
  {
    std::ofstream o(work_file(), std::ios::binary | std::ios::trunc);
    o.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  static const bool build = std::getenv("GRANUM_FUZZ_BUILD") && std::string(std::getenv("GRANUM_FUZZ_BUILD")) == "1";
  static auto log = std::make_shared<spdlog::logger>("fuzz", std::make_shared<spdlog::sinks::null_sink_mt>());
  granum::Runtime rt(std::vector<fs::path>{GRANUM_FUZZ_PLUGIN_DIR});
  rt.share_dir = GRANUM_FUZZ_SHARE_DIR;
  try {
    granum::Scenario sc = granum::load_scenario(work_file(), {}, rt);
    (void)sc.resolved_toml();
    if (build) (void)granum::build_scenario(sc, rt, log.get());
  } catch (const granum::ConfigError& e) {
    check_diagnostics(e.diagnostics());
  } catch (const granum::PluginError&) {
  }
  return 0;
}
