#include "run/run_checkpoints.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "granum/engine/simulation.hpp"
#include "granum/version.hpp"

namespace granum::run {

namespace fs = std::filesystem;

namespace {
std::string checkpoint_name(long long step) { return fmt::format("step_{:012d}.gck", step); }
}  // namespace

CheckpointHeader run_header(const fs::path& run_dir, const std::string& scenario, const std::vector<Override>& overrides,
                            const Scenario& sc) {
  CheckpointHeader h;
  h.granum_version = GRANUM_VERSION_STRING;
  h.run_dir = fs::absolute(run_dir).lexically_normal().string();
  h.scenario = fs::absolute(scenario).lexically_normal().string();
  for (const auto& o : overrides) h.overrides.push_back(o.key + "=" + o.value);
  h.resolved_scenario = sc.resolved_toml();
  return h;
}

CheckpointWriter::CheckpointWriter(fs::path dir, int keep, CheckpointHeader header, spdlog::logger* log)
    : dir_(std::move(dir)), keep_(keep), header_(std::move(header)), log_(log) {
  fs::create_directories(dir_);
}

void CheckpointWriter::adopt_existing(long long up_to_step) {
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().extension() == ".gck" && e.path().filename().string() <= checkpoint_name(up_to_step))
      written_.push_back(e.path());
  std::sort(written_.begin(), written_.end());
}

void CheckpointWriter::operator()(const Simulation& sim) {
  header_.step = sim.step_count();
  header_.time = sim.time();
  const fs::path file = dir_ / checkpoint_name(sim.step_count());
  const auto t0 = std::chrono::steady_clock::now();
  write_checkpoint(file, header_, sim);
  written_.push_back(file);
  while (written_.size() > static_cast<std::size_t>(keep_)) {
    std::error_code ec;
    fs::remove(written_.front(), ec);
    written_.erase(written_.begin());
  }
  if (log_)
    log_->info("checkpoint {} (t = {:.4f} s, {:.1f} MB, {:.2f} s)", file.string(), sim.time(),
               static_cast<double>(fs::file_size(file)) / 1e6,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void save_bed(const fs::path& run_dir, CheckpointHeader header, const Simulation& sim, spdlog::logger& log) {
  header.step = sim.step_count();
  header.time = sim.time();
  write_checkpoint(run_dir / "bed.gck", header, sim);
  log.info("bed for warm starts: {} (t = {:.4f} s, {} bodies)", (run_dir / "bed.gck").string(), sim.time(),
           sim.state().bodies.size());
}

}  // namespace granum::run
