#pragma once
// One scenario run as `granum run` performs it, owned by the library so that the command line, the tests and the
// campaign farm's children all run the same thing:
//   1. the scenario (or the checkpoint's own scenario, on restart) is loaded, validated, built and turned into a
//      Simulation; its memory need is estimated against this machine's memory;
//   2. only then is the run folder created (or, with `force`, an old run folder replaced as a whole); it receives
//      scenario.resolved.toml, granum.log (every line flushed), checkpoints, the observers' files, and last
//      results.json (granum/run/results_file.hpp);
//   3. a configuration error found while inserting the first bodies removes the folder this run made.
// Bad input throws ConfigError (exit 2 at the command line); a run that fails (instability, still pouring at its
// end, a failed check) is logged once and reported as RunStatus::failed (exit 3).
#include <spdlog/logger.h>

#include <filesystem>
#include <string>
#include <vector>

#include "granum/export.hpp"
#include "granum/run/results_file.hpp"
#include "granum/scenario/runtime.hpp"
#include "granum/scenario/scenario.hpp"

namespace granum::run {

struct RunOptions {
  std::string scenario;                   // empty with `restart`
  std::vector<Override> overrides;        // --set, in order (and --bed as start.bed)
  std::filesystem::path output;           // empty: granum_run_<scenario stem>, or the checkpoint's run folder
  std::filesystem::path restart;          // a checkpoint to continue bit for bit
  bool force = false;                     // replace an existing run folder
  int threads = -1;                       // -1: simulation.threads of the scenario; 0: every usable CPU
  std::string command_line;               // recorded in results.json
};

enum class RunStatus { ok, failed };

struct RunReport {
  RunStatus status = RunStatus::ok;
  std::filesystem::path dir;  // the run folder
  RunRecord record;           // what results.json holds (empty when the run failed before its end)
};

// Runs the scenario to its end (see above).
GRANUM_API RunReport run_scenario(const RunOptions& options, Runtime& rt, spdlog::logger& log);

// `granum check`: validates and builds the scenario and its Simulation without stepping or writing anything.
// Returns what to tell the user: the scenario's summary and what the run would cost (bodies, spheres, memory, steps,
// and wall time at the rate measured on the paper's drum).
GRANUM_API std::string check_scenario(const RunOptions& options, Runtime& rt, spdlog::logger& log);

}  // namespace granum::run
