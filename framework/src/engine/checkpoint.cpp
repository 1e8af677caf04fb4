// Checkpoint file format (see granum/engine/checkpoint.hpp). The CRC covers the whole file, so truncation, a flipped
// bit or a file that is not a checkpoint at all are all refused before a single state value is used.
#include "granum/engine/checkpoint.hpp"
#include "granum/engine/bed.hpp"

#include <boost/crc.hpp>
#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include "granum/core/atomic_file.hpp"
#include "granum/version.hpp"

namespace granum {

namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'N', 'U', 'M', 'C', 'K'};
constexpr std::uint32_t kByteOrder = 0x01020304u;

std::uint32_t crc32(std::string_view data) {
  boost::crc_32_type c;
  c.process_bytes(data.data(), data.size());
  return c.checksum();
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const CheckpointHeader& header, const Simulation& sim) {
  ByteWriter h;
  h.put(header.granum_version);
  h.put(header.run_dir);
  h.put(header.scenario);
  h.put(header.overrides);
  h.put(header.resolved_scenario);
  h.put(header.step);
  h.put(header.time);
  ByteWriter state;
  sim.save_state(state);
  ByteWriter all;
  all.put(kMagic);
  all.put(kCheckpointFormat);
  all.put(kByteOrder);
  all.put(h.bytes());
  all.put(state.bytes());
  std::string bytes = all.take();
  const std::uint32_t crc = crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  write_file_atomically(file, bytes);
}

namespace {

CheckpointFile read_checkpoint_file(const std::filesystem::path& file, bool same_version) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot open the checkpoint file", name));
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  auto fail = [&](const std::string& why) { return CheckpointError(fmt::format("{}: {}", name, why)); };
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw fail("not a Granum checkpoint (bad magic number)");
  if (bytes.size() < sizeof kMagic + 8 + sizeof(std::uint32_t)) throw fail("truncated checkpoint (no header)");
  ByteReader r(std::string_view(bytes).substr(0, bytes.size() - sizeof(std::uint32_t)));
  r.get<std::array<char, 8>>();
  const auto format = r.get<std::uint32_t>();
  const auto order = r.get<std::uint32_t>();
  if (order != kByteOrder) throw fail("checkpoint written on a machine with another byte order");
  if (format != kCheckpointFormat)
    throw fail(fmt::format("checkpoint format version {} is not supported (this Granum reads version {})", format,
                           kCheckpointFormat));
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  if (stored != crc32(std::string_view(bytes).substr(0, bytes.size() - sizeof stored)))
    throw fail("checksum mismatch: the checkpoint is truncated or corrupt");
  CheckpointFile out;
  std::string hb;
  try {
    r.get(hb);
    r.get(out.state);
    if (!r.at_end()) throw CheckpointError("trailing bytes");
    ByteReader h(hb);
    h.get(out.header.granum_version);
    h.get(out.header.run_dir);
    h.get(out.header.scenario);
    h.get(out.header.overrides);
    h.get(out.header.resolved_scenario);
    h.get(out.header.step);
    h.get(out.header.time);
  } catch (const CheckpointError& e) {
    throw fail(std::string("malformed checkpoint: ") + e.what());
  }
  if (same_version && out.header.granum_version != GRANUM_VERSION_STRING)
    throw fail(fmt::format("checkpoint written by Granum {}, this is Granum {}: restart it with that version",
                           out.header.granum_version, GRANUM_VERSION_STRING));
  return out;
}

}  // namespace

CheckpointFile read_checkpoint(const std::filesystem::path& file) { return read_checkpoint_file(file, true); }

Bed read_bed(const std::filesystem::path& file) {
  CheckpointFile ck = read_checkpoint_file(file, false);
  Bed bed;
  try {
    bed = Simulation::parse_bed(ck.state);
  } catch (const CheckpointError& e) {
    throw CheckpointError(fmt::format("{}: not a usable bed: {}", file.string(), e.what()));
  }
  bed.file = file;
  bed.resolved_scenario = std::move(ck.header.resolved_scenario);
  return bed;
}

}  // namespace granum
