#pragma once
// Runs every design point of a study as a scenario with --set overrides, each in its own run folder, each in its
// own `granum run` process (a crash or a failed check costs one point, never the campaign). A point is done when
// its results.json exists (written atomically by the run), so a killed campaign resumes with --resume and never
// loses or repeats a finished point. The response table (results.csv) is rewritten atomically after every point.
// The points run through the run farm (run_farm.hpp), so under mpirun they are dealt over the ranks; only the
// primary rank (mpi_context.hpp) writes design.csv and results.csv.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "granum/campaign/study_file.hpp"

namespace granum::campaign {

struct PointResult {
  int point = 0;       // 1-based, design standard order
  int run_order = 0;
  int replicate = 1;
  std::vector<double> factors;    // actual values
  std::vector<double> responses;  // NaN when failed
  std::string status;  // "done", "failed", "pending"
  std::string error;
  double wall_time_s = 0;
};

struct CampaignOptions {
  std::filesystem::path output;    // campaign folder
  std::filesystem::path granum_exe;
  bool resume = false;
  bool force = false;
  int jobs = 0;                    // 0 = the study's value
  int threads_per_run = 0;         // 0 = cores / jobs
  std::function<void(const std::string&)> progress;  // one line per finished point with ETA
};

struct CampaignResult {
  std::vector<PointResult> points;
  int done = 0, failed = 0, skipped = 0;  // skipped = already done before this invocation (resume)
};

GRANUM_API CampaignResult run_campaign(const StudySpec& spec, const CampaignOptions& options);
// Reads results.csv of a campaign folder back.
GRANUM_API std::vector<PointResult> read_results(const StudySpec& spec, const std::filesystem::path& folder);
GRANUM_API std::string results_csv(const StudySpec& spec, const std::vector<PointResult>& points);

}  // namespace granum::campaign
