#pragma once
// A farm of scenario runs: each request is one `granum run SCENARIO --set …` in its own process and its own run
// folder (<output>/points/<name>/), so a crash or a failed check costs one run, never the farm. A run is done when
// its results.json exists (written atomically by the run), so a killed farm resumes and never loses or repeats a
// finished run. The calibration campaign (campaign_runner.hpp) and the simulation-backed trace
// (granum/trace/simulation_trace.hpp) both run their scenarios through this one farm.
//
// Under `mpirun -n N` (when Granum is built with MPI) the requests are dealt over the ranks (request i to rank
// i mod N, each rank running at most `jobs` at once); every rank returns the complete outcome list, read back from
// the shared run folders after all ranks finished, so the caller's analysis is the same on every rank and only the
// primary rank (mpi_context.hpp) writes reports.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "granum/export.hpp"

namespace granum::campaign {

struct RunRequest {
  std::string name;                 // folder name under <output>/points/: unique, [A-Za-z0-9_.-] only
  std::filesystem::path scenario;   // the base scenario file
  std::vector<std::string> sets;    // "dotted.key=value" overrides, applied in order (as `--set`)
};

struct RunOutcome {
  std::string status = "pending";   // "done" or "failed"
  std::string error;                // why it failed (the run's failures[0], its exit code and log tail, a signal)
  std::map<std::string, double> results;  // the numeric entries of results.json "results"
  double wall_time_s = 0;
  bool skipped = false;             // already done before this call (resume): not run again
  int rank = 0;                     // the MPI rank that ran it (0 without MPI)
};

struct FarmOptions {
  std::filesystem::path output;     // the farm folder; runs go to <output>/points/<name>/
  std::filesystem::path granum_exe; // the `granum` executable that runs each scenario
  // A request whose folder already holds a complete results.json (no failures, every required result) is not re-run.
  bool resume = true;
  int jobs = 1;                     // concurrent runs (per MPI rank)
  int threads_per_run = 0;          // 0 = cores / jobs
  // One line per finished run with its status and an ETA (called on the rank that ran it).
  std::function<void(const std::string&)> progress;
  // Called after every finished run (on the rank that ran it) with its index into `requests`.
  std::function<void(std::size_t, const RunOutcome&)> on_finished;
  // Called when a run starts (on the rank that starts it) with its index into `requests`.
  std::function<void(std::size_t)> on_started;
  // Results every run must produce: a run whose results.json lacks one (or holds no number for it) is failed, and
  // is run again on resume.
  std::vector<std::string> required_results;
};

// Runs every request not done yet; returns one outcome per request, in request order.
GRANUM_API std::vector<RunOutcome> run_farm(const std::vector<RunRequest>& requests, const FarmOptions& options);

// Reads a finished run folder back (false when it holds no complete results.json).
GRANUM_API bool read_run_outcome(const std::filesystem::path& run_dir, RunOutcome& out);

// The outcome of every request as the farm folder holds it now, on any rank, at any time: the farm's record of a
// finished run (<output>/points/<name>.outcome.json, written by the rank that ran it, also for a run that failed
// before writing results.json), else the run's results.json, else "pending".
GRANUM_API std::vector<RunOutcome> read_farm_outcomes(const std::vector<RunRequest>& requests,
                                                      const std::filesystem::path& output);

}  // namespace granum::campaign
