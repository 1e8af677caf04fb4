// STL reading (ASCII/binary detection, tokenising with line numbers, welding, validation) and writing.
#include "granum/geometry/stl.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "granum/core/atomic_file.hpp"

namespace granum {
namespace {

static_assert(std::endian::native == std::endian::little, "STL I/O assumes a little-endian host");

struct RawFacet {
  std::array<Vec3, 3> v;
  std::string where;  // "file:line" or "file: facet k" for messages
};

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw StlError(where + ": " + what); }

bool iequals_prefix(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  return true;
}

// ---- binary ----
std::vector<RawFacet> parse_binary(std::string_view b, std::string_view source) {
  const std::string src(source);
  if (b.size() < 84) fail(src, "binary STL shorter than its 84-byte header (" + std::to_string(b.size()) + " bytes)");
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  const std::uint64_t expected = 84 + 50ull * n;
  if (b.size() != expected)
    fail(src, "binary STL size " + std::to_string(b.size()) + " bytes does not match 84 + 50 x " + std::to_string(n) +
                  " facets = " + std::to_string(expected) + " bytes (truncated or not an STL file)");
  std::vector<RawFacet> out;
  out.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const char* p = b.data() + 84 + 50ull * k + 12;  // skip the stored normal: we use the winding
    RawFacet f;
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      std::memcpy(xyz, p + 12 * c, 12);
      f.v[c] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
    f.where = src + ": facet " + std::to_string(k);
    out.push_back(std::move(f));
  }
  return out;
}

// ---- ASCII ----
struct Token {
  std::string_view text;
  std::size_t line;
};

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> t;
  std::size_t line = 1, i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      const std::size_t j0 = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      t.push_back({s.substr(j0, i - j0), line});
    }
  }
  return t;
}

std::vector<RawFacet> parse_ascii(std::string_view s, std::string_view source) {
  const std::string src(source);
  const std::vector<Token> tok = tokenize(s);
  std::size_t i = 0;
  auto where = [&](std::size_t k) {
    const std::size_t line = k < tok.size() ? tok[k].line : (tok.empty() ? 1 : tok.back().line);
    return src + ":" + std::to_string(line);
  };
  auto expect = [&](std::string_view word) {
    if (i >= tok.size()) fail(where(i), "unexpected end of file, expected '" + std::string(word) + "'");
    if (!iequals_prefix(tok[i].text, word) || tok[i].text.size() != word.size())
      fail(where(i), "expected '" + std::string(word) + "', found '" + std::string(tok[i].text) + "'");
    ++i;
  };
  auto number = [&]() -> Real {
    if (i >= tok.size()) fail(where(i), "unexpected end of file, expected a number");
    const std::string_view t = tok[i].text;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size()) fail(where(i), "not a number: '" + std::string(t) + "'");
    ++i;
    return v;
  };
  std::vector<RawFacet> out;
  expect("solid");
  // The solid's name is free text up to the end of its line.
  const std::size_t name_line = tok[i - 1].line;
  while (i < tok.size() && tok[i].line == name_line) ++i;
  while (true) {
    if (i >= tok.size()) fail(where(i), "unexpected end of file, expected 'facet' or 'endsolid'");
    if (iequals_prefix(tok[i].text, "endsolid")) {
      const std::size_t end_line = tok[i].line;
      ++i;
      while (i < tok.size() && tok[i].line == end_line) ++i;
      if (i >= tok.size()) break;
      expect("solid");  // several solids in one file: accept them all
      const std::size_t l = tok[i - 1].line;
      while (i < tok.size() && tok[i].line == l) ++i;
      continue;
    }
    RawFacet f;
    f.where = where(i);
    expect("facet");
    expect("normal");
    for (int c = 0; c < 3; ++c) (void)number();  // stored normal ignored: orientation comes from the winding
    expect("outer");
    expect("loop");
    for (int c = 0; c < 3; ++c) {
      if (i < tok.size() && iequals_prefix(tok[i].text, "endloop"))
        fail(where(i), "facet has " + std::to_string(c) + " vertices, expected 3");
      const std::size_t vline = i;
      expect("vertex");
      for (int d = 0; d < 3; ++d) f.v[c][d] = number();
      if (!f.v[c].allFinite()) fail(where(vline), "vertex coordinate is NaN or infinite");
    }
    if (i < tok.size() && iequals_prefix(tok[i].text, "vertex")) fail(where(i), "facet has more than 3 vertices");
    expect("endloop");
    expect("endfacet");
    out.push_back(std::move(f));
  }
  return out;
}

bool looks_ascii(std::string_view b) {
  std::size_t i = 0;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  if (!iequals_prefix(b.substr(i), "solid")) return false;
  // Binary exporters often write "solid ..." into the header too: then the size rule and the absence of the
  // keywords decide.
  const std::string_view head = b.substr(0, std::min<std::size_t>(b.size(), 4096));
  const bool has_keywords = head.find("facet") != std::string_view::npos || head.find("endsolid") != std::string_view::npos;
  if (has_keywords) return true;
  if (b.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, b.data() + 80, 4);
    if (84 + 50ull * n == b.size()) return false;
  }
  return true;
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

TriangleMesh weld_and_validate(const std::vector<RawFacet>& facets, std::string_view source,
                               const StlReadOptions& opt, std::vector<std::string>* warnings) {
  if (facets.empty()) fail(std::string(source), "mesh has no facets");
  Vec3 lo = Vec3::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
  for (const RawFacet& f : facets)
    for (const Vec3& v : f.v) {
      if (!v.allFinite()) fail(f.where, "vertex coordinate is NaN or infinite");
      lo = lo.cwiseMin(v * opt.scale);
      hi = hi.cwiseMax(v * opt.scale);
    }
  const Real diag = (hi - lo).norm();
  Real tol = opt.weld_tolerance > 0 ? opt.weld_tolerance : 1e-7 * diag;
  tol = std::max(tol, 1e-12 * diag);  // keeps cell indices far from int64 overflow
  const Real cell = tol > 0 ? tol : 1.0;
  TriangleMesh mesh;
  std::unordered_map<CellKey, std::vector<Index>, CellHash> grid;
  auto key_of = [&](const Vec3& p) {
    return CellKey{static_cast<std::int64_t>(std::floor((p.x() - lo.x()) / cell)),
                   static_cast<std::int64_t>(std::floor((p.y() - lo.y()) / cell)),
                   static_cast<std::int64_t>(std::floor((p.z() - lo.z()) / cell))};
  };
  auto vertex_index = [&](const Vec3& p) -> Index {
    const CellKey k = key_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (Index idx : it->second)
            if ((mesh.vertices[idx] - p).norm() <= tol) return idx;  // first-come: deterministic
        }
    const Index idx = static_cast<Index>(mesh.vertices.size());
    mesh.vertices.push_back(p);
    grid[k].push_back(idx);
    return idx;
  };
  std::size_t dropped = 0;
  for (const RawFacet& f : facets) {
    std::array<Index, 3> t{};
    for (int c = 0; c < 3; ++c) t[c] = vertex_index(f.v[c] * opt.scale);
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Real e2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const Real area = 0.5 * (b - a).cross(c - a).norm();
    const bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area > opt.zero_area_relative * e2);
    if (degenerate) {
      std::ostringstream os;
      os << "zero-area (degenerate) triangle, area " << area << " m^2";
      if (opt.zero_area_is_error) fail(f.where, os.str());
      ++dropped;
      if (warnings) warnings->push_back(f.where + ": " + os.str() + " dropped");
      continue;
    }
    mesh.triangles.push_back(t);
  }
  if (mesh.triangles.empty())
    fail(std::string(source), "mesh is empty after dropping " + std::to_string(dropped) + " degenerate triangles");
  return mesh;
}

void append_f32(std::string& out, Real v) {
  const float f = static_cast<float>(v);
  char b[4];
  std::memcpy(b, &f, 4);
  out.append(b, 4);
}

}  // namespace

TriangleMesh parse_stl(std::string_view bytes, std::string_view source, const StlReadOptions& options,
                       std::vector<std::string>* warnings) {
  if (bytes.empty()) fail(std::string(source), "file is empty");
  const auto facets = looks_ascii(bytes) ? parse_ascii(bytes, source) : parse_binary(bytes, source);
  return weld_and_validate(facets, source, options, warnings);
}

TriangleMesh read_stl(const std::filesystem::path& path, const StlReadOptions& options,
                      std::vector<std::string>* warnings) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw StlError(path.string() + ": not a regular file (a folder or a device is no STL file)");  // /dev/zero never ends
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StlError(path.string() + ": cannot open STL file");
  std::ostringstream os;
  os << in.rdbuf();
  const std::string bytes = os.str();
  return parse_stl(bytes, path.string(), options, warnings);
}

std::string stl_binary_bytes(const TriangleMesh& mesh, std::string_view header) {
  std::string h(header.substr(0, 80));
  if (iequals_prefix(h, "solid")) h = ("binary " + h).substr(0, 80);  // never let a binary file look ASCII
  h.resize(80, ' ');
  std::string out = h;
  const std::uint32_t n = static_cast<std::uint32_t>(mesh.triangles.size());
  char nb[4];
  std::memcpy(nb, &n, 4);
  out.append(nb, 4);
  out.reserve(84 + 50ull * n);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 nrm = triangle_normal(mesh, t);
    for (int d = 0; d < 3; ++d) append_f32(out, nrm[d]);
    for (Index vi : mesh.triangles[t])
      for (int d = 0; d < 3; ++d) append_f32(out, mesh.vertices[vi][d]);
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

void write_stl_binary(const std::filesystem::path& path, const TriangleMesh& mesh, std::string_view header) {
  write_file_atomically(path, stl_binary_bytes(mesh, header));
}

std::string stl_ascii_text(const TriangleMesh& mesh, std::string_view name) {
  std::ostringstream os;
  os.precision(9);
  os << "solid " << name << "\n";
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 n = triangle_normal(mesh, t);
    os << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (Index vi : mesh.triangles[t]) {
      const Vec3& v = mesh.vertices[vi];
      os << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << "\n";
    }
    os << "    endloop\n  endfacet\n";
  }
  os << "endsolid " << name << "\n";
  return os.str();
}

}  // namespace granum
