#pragma once
// RUN/results.json: what a finished run reports (its named results, the checks that failed, where it came from).
// The run writes it last, atomically; the campaign farm and the tests read it back through read_results_file().
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "granum/export.hpp"

namespace granum::run {

struct WarmStartRecord {
  std::string bed;
  double bed_time_s = 0;
  double settle_s = 0;
};

struct Provenance {
  std::string granum_version, git_commit, command_line, resolved_scenario_fnv1a, engine_build;
  int threads = 0;
  long long seed = 0;
};

struct RunRecord {
  std::string scenario;
  long long steps = 0;
  double simulated_time_s = 0, dt_s = 0, wall_time_s = 0;
  std::size_t bodies = 0, spheres = 0;
  std::string state_digest;  // 16 hex digits of Simulation::state_digest()
  Provenance provenance;
  std::string restarted_from;            // the checkpoint, when the run was restarted
  std::optional<WarmStartRecord> warm_start;
  std::map<std::string, double> results;  // written shortest-round-trip: read back bit for bit
  std::vector<std::string> failures;      // empty: the run passed its checks
};

GRANUM_API void write_results_file(const std::filesystem::path& run_dir, const RunRecord& record);

// The record in run_dir/results.json; nullopt when there is none or it cannot be read (the file is renamed into
// place whole, so an unreadable one is not a half-written one). Numbers only are taken from "results".
GRANUM_API std::optional<RunRecord> read_results_file(const std::filesystem::path& run_dir);

}  // namespace granum::run
