// libFuzzer target for the STL reader (granum/geometry/stl.hpp): arbitrary bytes, ASCII or binary.
// Contract checked: parse_stl either returns a mesh whose triangles index existing vertices and whose vertices are
// finite, or throws StlError. Any other exception, a sanitizer report, a hang or an out-of-memory is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "granum/geometry/stl.hpp"

namespace {

void check_mesh(const granum::TriangleMesh& m) {
  const auto n = static_cast<granum::Index>(m.vertices.size());
  for (const auto& v : m.vertices) {
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
      std::fprintf(stderr, "fuzz_stl: parse_stl returned a non-finite vertex\n");
      std::abort();
    }
  }
  for (const auto& t : m.triangles) {
    for (auto i : t) {
      if (i < 0 || i >= n) {
        std::fprintf(stderr, "fuzz_stl: triangle index %lld out of range (%lld vertices)\n",
                     static_cast<long long>(i), static_cast<long long>(n));
        std::abort();
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // Both policies for degenerate triangles: an error (default) and dropped with a warning.
  for (bool zero_area_is_error : {true, false}) {
    granum::StlReadOptions opt;
    opt.zero_area_is_error = zero_area_is_error;
    std::vector<std::string> warnings;
    try {
      check_mesh(granum::parse_stl(bytes, "fuzz.stl", opt, &warnings));
    } catch (const granum::StlError&) {
      // the documented way to refuse input
    }
  }
  return 0;
}
