#pragma once
// The checkpoints a run writes (RUN/<directory>/step_NNNNNNNNNNNN.gck, the newest `keep` kept) and its bed for
// warm starts (RUN/bed.gck). Every one carries the run's header: the resolved scenario, the scenario file and the
// overrides, so that `granum run --restart` can check that it continues the same run.
#include <spdlog/logger.h>

#include <filesystem>
#include <string>
#include <vector>

#include "granum/engine/checkpoint.hpp"
#include "granum/scenario/scenario.hpp"

namespace granum::run {

CheckpointHeader run_header(const std::filesystem::path& run_dir, const std::string& scenario,
                            const std::vector<Override>& overrides, const Scenario& sc);

class CheckpointWriter {
 public:
  CheckpointWriter(std::filesystem::path dir, int keep, CheckpointHeader header, spdlog::logger* log);
  // A restarted run: the checkpoints already there, up to the one restarted from, count against `keep`.
  void adopt_existing(long long up_to_step);
  void operator()(const Simulation& sim);
  // The newest checkpoint written (empty before the first), named in the log when a run fails.
  std::filesystem::path last() const { return written_.empty() ? std::filesystem::path() : written_.back(); }

 private:
  std::filesystem::path dir_;
  int keep_ = 2;
  CheckpointHeader header_;
  spdlog::logger* log_ = nullptr;
  std::vector<std::filesystem::path> written_;
};

// Writes RUN/bed.gck from the simulation as it is now.
void save_bed(const std::filesystem::path& run_dir, CheckpointHeader header, const Simulation& sim,
              spdlog::logger& log);

}  // namespace granum::run
