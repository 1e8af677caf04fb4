#pragma once
// The run folder's life: chosen and checked before anything is written, replaced as a whole with --force (and only
// when it is a run folder), and removed again when the run that made it stops on a configuration error.
#include <filesystem>
#include <string>

namespace granum::run {

class RunFolder {
 public:
  // `output` empty: granum_run_<stem of scenario>. Throws ConfigError at --output for a folder that is in use
  // (not empty, and no --force) or that --force may not empty (not a run folder).
  static RunFolder plan(const std::filesystem::path& output, const std::string& scenario, bool force);
  // The folder of the run a checkpoint continues (no check: restart appends to its own run).
  static RunFolder existing(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  // Empties the old run (with --force) and creates the folder. Call once the run is known to be valid.
  void open();
  // After a configuration error: removes what this run wrote, if it made the folder (never a restarted run's).
  void discard() noexcept;

 private:
  std::filesystem::path dir_;
  bool replace_ = false;  // an old run folder is emptied by open()
  bool owned_ = false;    // this run made (or replaced) the folder
};

}  // namespace granum::run
