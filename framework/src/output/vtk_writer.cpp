// VTK XML writers (.vtu particles, .vtp meshes, .pvd collection), ASCII format.
#include "granum/output/vtk_writer.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "granum/core/atomic_file.hpp"
#include "granum/io/xml.hpp"

namespace granum {
namespace {

using Buf = fmt::memory_buffer;

void check_size(std::size_t got, std::size_t n, const char* what) {
  if (got != 0 && got != n)
    throw std::invalid_argument(fmt::format("VTK particle frame: '{}' has {} entries for {} spheres", what, got, n));
}

void open_array(Buf& b, const char* type, std::string_view name, int comps) {
  fmt::format_to(std::back_inserter(b), "        <DataArray type=\"{}\"", type);
  if (!name.empty()) fmt::format_to(std::back_inserter(b), " Name=\"{}\"", xml_escape(name));
  if (comps > 1) fmt::format_to(std::back_inserter(b), " NumberOfComponents=\"{}\"", comps);
  fmt::format_to(std::back_inserter(b), " format=\"ascii\">\n");
}
void close_array(Buf& b) { fmt::format_to(std::back_inserter(b), "\n        </DataArray>\n"); }

// Values are written 6 per line; %.17g round-trips doubles exactly.
void reals(Buf& b, std::string_view name, std::span<const Real> v, std::size_t n) {
  open_array(b, "Float64", name, 1);
  for (std::size_t i = 0; i < n; ++i)
    fmt::format_to(std::back_inserter(b), "{}{:.17g}", i == 0 ? "" : (i % 6 ? " " : "\n"), v.empty() ? 0.0 : v[i]);
  close_array(b);
}
void ints(Buf& b, std::string_view name, std::span<const Index> v, std::size_t n) {
  open_array(b, "Int32", name, 1);
  for (std::size_t i = 0; i < n; ++i)
    fmt::format_to(std::back_inserter(b), "{}{}", i == 0 ? "" : (i % 12 ? " " : "\n"), v.empty() ? 0 : v[i]);
  close_array(b);
}
void vecs(Buf& b, std::string_view name, std::span<const Vec3> v, std::size_t n) {
  open_array(b, "Float64", name, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = v.empty() ? Vec3::Zero() : v[i];
    fmt::format_to(std::back_inserter(b), "{}{:.17g} {:.17g} {:.17g}", i == 0 ? "" : (i % 2 ? " " : "\n"), x[0], x[1], x[2]);
  }
  close_array(b);
}

void quats(Buf& b, std::string_view name, std::span<const Quat> v, std::size_t n) {
  open_array(b, "Float64", name, 4);
  for (std::size_t i = 0; i < n; ++i) {
    const Quat q = v.empty() ? Quat::Identity() : v[i];
    fmt::format_to(std::back_inserter(b), "{}{:.17g} {:.17g} {:.17g} {:.17g}", i == 0 ? "" : (i % 2 ? " " : "\n"), q.w(),
                   q.x(), q.y(), q.z());
  }
  close_array(b);
}

const char* kHeader = "<?xml version=\"1.0\"?>\n";

}  // namespace

std::string vtu_particles_text(const ParticleFrameView& f) {
  const std::size_t n = f.centres.size();
  if (f.radii.size() != n) throw std::invalid_argument("VTK particle frame: radii and centres differ in size");
  check_size(f.body_id.size(), n, "body_id");
  check_size(f.velocity.size(), n, "velocity");
  check_size(f.angular_velocity.size(), n, "angular_velocity");
  check_size(f.contact_count.size(), n, "contact_count");
  check_size(f.orientation.size(), n, "orientation");
  check_size(f.material.size(), n, "material");
  check_size(f.force.size(), n, "force");
  for (const auto& [name, v] : f.extra_scalars) {
    if (v.size() != n) throw std::invalid_argument("VTK particle frame: extra array '" + name + "' has the wrong size");
  }
  Buf b;
  fmt::format_to(std::back_inserter(b), "{}<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
                 "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n", kHeader, n, n);
  reals(b, "radius", f.radii, n);
  ints(b, "body_id", f.body_id, n);
  vecs(b, "velocity", f.velocity, n);
  vecs(b, "angular_velocity", f.angular_velocity, n);
  ints(b, "contact_count", f.contact_count, n);
  quats(b, "orientation", f.orientation, n);
  ints(b, "material", f.material, n);
  vecs(b, "force", f.force, n);
  for (const auto& [name, v] : f.extra_scalars) reals(b, name, v, n);
  fmt::format_to(std::back_inserter(b), "      </PointData>\n      <Points>\n");
  vecs(b, "", f.centres, n);
  fmt::format_to(std::back_inserter(b), "      </Points>\n      <Cells>\n");
  // One VTK_VERTEX (type 1) per point: connectivity i, offsets i + 1.
  open_array(b, "Int64", "connectivity", 1);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(b), "{}{}", i == 0 ? "" : (i % 12 ? " " : "\n"), i);
  close_array(b);
  open_array(b, "Int64", "offsets", 1);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(b), "{}{}", i == 0 ? "" : (i % 12 ? " " : "\n"), i + 1);
  close_array(b);
  open_array(b, "UInt8", "types", 1);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(b), "{}1", i == 0 ? "" : (i % 24 ? " " : "\n"));
  close_array(b);
  fmt::format_to(std::back_inserter(b), "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  return fmt::to_string(b);
}

void write_vtu_particles(const std::filesystem::path& path, const ParticleFrameView& frame) {
  write_file_atomically(path, vtu_particles_text(frame));
}

std::string vtp_contacts_text(std::span<const ContactLine> lines) {
  const std::size_t n = lines.size();
  Buf b;
  fmt::format_to(std::back_inserter(b), "{}<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" "
                 "NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", kHeader, 2 * n, n);
  std::vector<Vec3> points, force;
  std::vector<Real> fn;
  std::vector<Index> wall;
  for (const ContactLine& l : lines) {
    points.push_back(l.a), points.push_back(l.b);
    force.push_back(l.force), fn.push_back(l.normal_force), wall.push_back(l.wall ? 1 : 0);
  }
  fmt::format_to(std::back_inserter(b), "      <CellData Scalars=\"normal_force\" Vectors=\"force\">\n");
  reals(b, "normal_force", fn, n);
  vecs(b, "force", force, n);
  ints(b, "wall", wall, n);
  fmt::format_to(std::back_inserter(b), "      </CellData>\n      <Points>\n");
  vecs(b, "", points, 2 * n);
  fmt::format_to(std::back_inserter(b), "      </Points>\n      <Lines>\n");
  open_array(b, "Int64", "connectivity", 1);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(b), "{}{} {}", i == 0 ? "" : (i % 6 ? " " : "\n"), 2 * i, 2 * i + 1);
  close_array(b);
  open_array(b, "Int64", "offsets", 1);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(b), "{}{}", i == 0 ? "" : (i % 12 ? " " : "\n"), 2 * (i + 1));
  close_array(b);
  fmt::format_to(std::back_inserter(b), "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  return fmt::to_string(b);
}

void write_vtp_contacts(const std::filesystem::path& path, std::span<const ContactLine> lines) {
  write_file_atomically(path, vtp_contacts_text(lines));
}

std::string vtp_mesh_text(const TriangleMesh& m, std::span<const Index> part) {
  const std::size_t nv = m.vertices.size(), nt = m.triangles.size();
  if (!part.empty() && part.size() != nt) throw std::invalid_argument("VTK mesh: cell_part size differs from triangles");
  Buf b;
  fmt::format_to(std::back_inserter(b), "{}<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" "
                 "NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n", kHeader, nv, nt);
  if (!part.empty()) {
    fmt::format_to(std::back_inserter(b), "      <CellData Scalars=\"part\">\n");
    ints(b, "part", part, nt);
    fmt::format_to(std::back_inserter(b), "      </CellData>\n");
  }
  fmt::format_to(std::back_inserter(b), "      <Points>\n");
  vecs(b, "", m.vertices, nv);
  fmt::format_to(std::back_inserter(b), "      </Points>\n      <Polys>\n");
  open_array(b, "Int64", "connectivity", 1);
  for (std::size_t t = 0; t < nt; ++t)
    fmt::format_to(std::back_inserter(b), "{}{} {} {}", t == 0 ? "" : (t % 4 ? " " : "\n"), m.triangles[t][0],
                   m.triangles[t][1], m.triangles[t][2]);
  close_array(b);
  open_array(b, "Int64", "offsets", 1);
  for (std::size_t t = 0; t < nt; ++t) fmt::format_to(std::back_inserter(b), "{}{}", t == 0 ? "" : (t % 12 ? " " : "\n"), 3 * (t + 1));
  close_array(b);
  fmt::format_to(std::back_inserter(b), "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  return fmt::to_string(b);
}

void write_vtp_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, std::span<const Index> part) {
  write_file_atomically(path, vtp_mesh_text(mesh, part));
}

PvdCollection::PvdCollection(std::filesystem::path p) : path_(std::move(p)) {}

void PvdCollection::add(Real time, const std::filesystem::path& file, int part) {
  const auto base = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  std::filesystem::path rel = file.is_absolute() ? file.lexically_relative(base) : file;
  if (rel.empty()) rel = file;
  entries_.push_back({time, part, rel.generic_string()});
  write_file_atomically(path_, text());
}

std::string PvdCollection::text() const {
  Buf b;
  fmt::format_to(std::back_inserter(b), "{}<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n", kHeader);
  for (const Entry& e : entries_)
    fmt::format_to(std::back_inserter(b), "    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time,
                   e.part, xml_escape(e.file));
  fmt::format_to(std::back_inserter(b), "  </Collection>\n</VTKFile>\n");
  return fmt::to_string(b);
}

}  // namespace granum
