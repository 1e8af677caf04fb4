#pragma once
// Checkpoint files: a simulation's complete state plus what is needed to rebuild the same simulation (the scenario
// path, its --set overrides and its resolved text, compared on restart so a changed scenario is refused).
//
// Layout (all integers little-endian as written by this machine; the header's byte-order mark rejects others):
//   "GRANUMCK"  u32 format version  u32 byte-order mark 0x01020304
//   u64 n + n bytes   header (ByteWriter: granum version, run folder, scenario path, overrides, resolved scenario,
//                     step, time)
//   u64 n + n bytes   engine state (Simulation::save_state)
//   u32               CRC-32 of everything before it
// Files are written atomically (temporary file, fsync, rename): a crash leaves the previous checkpoint intact.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "granum/engine/simulation.hpp"
#include "granum/export.hpp"

namespace granum {

inline constexpr std::uint32_t kCheckpointFormat = 2;  // 2: body ids and the renumbering count

struct CheckpointHeader {
  std::string granum_version;
  std::string run_dir;                 // the run folder the checkpoint belongs to (absolute)
  std::string scenario;                // scenario file as given on the command line (absolute)
  std::vector<std::string> overrides;  // "key=value", in order
  std::string resolved_scenario;       // Scenario::resolved_toml() of the run
  long long step = 0;
  double time = 0;
};

struct CheckpointFile {
  CheckpointHeader header;
  std::string state;  // for Simulation::load_state
};

// Serialises `sim` and writes `file` atomically.
GRANUM_API void write_checkpoint(const std::filesystem::path& file, const CheckpointHeader& header,
                                 const Simulation& sim);
// Reads and verifies magic, format version, byte order, Granum version and checksum. Throws CheckpointError with
// the file name and what is wrong (never returns a partly read file).
GRANUM_API CheckpointFile read_checkpoint(const std::filesystem::path& file);

}  // namespace granum
