#pragma once
// VTK XML output that ParaView opens: particles as an UnstructuredGrid (.vtu, one VTK_VERTEX cell per sphere so
// they render with the "Point Gaussian" or glyph filters scaled by `radius`), wall meshes as PolyData (.vtp), and a
// .pvd collection that lists the frames with their times. Format "ascii" (no base64/compression: simplest to read,
// check and diff); Float64 for reals, Int32 for ids and counts, byte_order="LittleEndian" (required by the schema
// even for ascii). Every file is written atomically, the .pvd rewritten after each frame, so a crashed run leaves
// a collection that opens.
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "granum/core/byte_stream.hpp"
#include "granum/core/types.hpp"
#include "granum/geometry/triangle_mesh.hpp"

namespace granum {

// One frame of particles. centres and radii are required; each other field is either empty (written as zeros, so
// every frame has the same arrays — ParaView needs that for a time series) or has one entry per sphere.
struct ParticleFrameView {
  std::span<const Vec3> centres;
  std::span<const Real> radii;
  std::span<const Index> body_id;
  std::span<const Vec3> velocity;          // m/s (of the sphere's material point, or of the body: caller's choice)
  std::span<const Vec3> angular_velocity;  // rad/s
  std::span<const Index> contact_count;
  std::span<const Quat> orientation;       // of the sphere's body, written as 4 components w, x, y, z
  std::span<const Index> material;         // material index (MaterialTable order)
  std::span<const Vec3> force;             // sum of the contact forces on the sphere, N
  std::vector<std::pair<std::string, std::span<const Real>>> extra_scalars;  // more Float64 point arrays
};

// Throws std::invalid_argument when a non-empty field's size differs from centres.size().
std::string vtu_particles_text(const ParticleFrameView& frame);
void write_vtu_particles(const std::filesystem::path& path, const ParticleFrameView& frame);

// The contact network (force chains): one line per touching contact, from sphere i's centre to sphere j's (or to
// the contact point on a wall), with cell arrays "force" (on i, N), "normal_force" (N, > 0 pushing apart) and
// "wall" (1 for a wall contact). In ParaView: Tube filter, radius scaled by normal_force.
struct ContactLine {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  Real normal_force = 0;
  bool wall = false;
};
std::string vtp_contacts_text(std::span<const ContactLine> lines);
void write_vtp_contacts(const std::filesystem::path& path, std::span<const ContactLine> lines);

// Triangles as PolyData Polys. `cell_part` (optional, one per triangle) becomes the Int32 cell array "part"
// (e.g. 0 shell, 1 base, 2 cover) so walls can be coloured by part.
std::string vtp_mesh_text(const TriangleMesh& mesh, std::span<const Index> cell_part = {});
void write_vtp_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, std::span<const Index> cell_part = {});

// Time series index (.pvd). Files are stored relative to the .pvd's folder (they should live below it).
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path pvd_path);
  // Records a dataset and rewrites the .pvd atomically. `part` distinguishes datasets of the same time
  // (particles = 0, walls = 1, …).
  void add(Real time, const std::filesystem::path& file, int part = 0);
  std::string text() const;
  const std::filesystem::path& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }
  // Checkpoints: the recorded datasets (the files themselves are already on disk).
  void save_state(ByteWriter& w) const {
    w.put<std::uint64_t>(entries_.size());
    for (const auto& e : entries_) {
      w.put(e.time);
      w.put(e.part);
      w.put(e.file);
    }
  }
  void load_state(ByteReader& r) {
    entries_.resize(static_cast<std::size_t>(r.get<std::uint64_t>()));
    for (auto& e : entries_) {
      r.get(e.time);
      r.get(e.part);
      r.get(e.file);
    }
  }

 private:
  struct Entry {
    Real time;
    int part;
    std::string file;
  };
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace granum
