#pragma once
// STL reader (ASCII and binary) with vertex welding and strict validation, and STL writers.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "granum/geometry/triangle_mesh.hpp"

namespace granum {

// Every problem is reported as "<file>:<line>: <what>" (ASCII) or "<file>: facet <k>: <what>" (binary).
class StlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StlReadOptions {
  Real scale = 1.0;  // multiply coordinates (e.g. 1e-3 for a CAD file in mm)
  // Vertices closer than this are merged (after scaling). ≤ 0: 1e-7 × bounding-box diagonal (STL stores every
  // facet's corners separately and float32 round-off makes shared corners differ in the last bits).
  Real weld_tolerance = -1;
  // A triangle whose area is below zero_area_relative × (longest edge)² after welding is degenerate (zero area,
  // needle or collapsed by welding): an error by default, because a wall with holes or slivers gives spurious
  // contacts; with zero_area_is_error = false it is dropped and reported in `warnings`.
  bool zero_area_is_error = true;
  Real zero_area_relative = 1e-12;
};

// Reads a file; ASCII vs binary is decided by content (a binary file may also begin with "solid").
TriangleMesh read_stl(const std::filesystem::path& path, const StlReadOptions& options = {},
                      std::vector<std::string>* warnings = nullptr);
// Same on bytes in memory; `source` names them in error messages.
TriangleMesh parse_stl(std::string_view bytes, std::string_view source, const StlReadOptions& options = {},
                       std::vector<std::string>* warnings = nullptr);

// Binary STL (80-byte header, float32 little-endian, facet normals from the winding), written atomically.
void write_stl_binary(const std::filesystem::path& path, const TriangleMesh& mesh, std::string_view header = "granum");
std::string stl_binary_bytes(const TriangleMesh& mesh, std::string_view header = "granum");
// ASCII STL text ("%.9g" coordinates: float32 round trip), mainly for tests and hand inspection.
std::string stl_ascii_text(const TriangleMesh& mesh, std::string_view solid_name = "granum");

}  // namespace granum
