#include "granum/engine/build_isa.hpp"

#include <dlfcn.h>

#include <string>

namespace granum {

#ifndef GRANUM_ENGINE_ISA
#define GRANUM_ENGINE_ISA "baseline"  // framework/CMakeLists.txt defines "avx2" for the glibc-hwcaps copy
#endif

const char* engine_isa() { return GRANUM_ENGINE_ISA; }

std::filesystem::path engine_library_path() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&engine_isa), &info) == 0 || !info.dli_fname) return {};
  const std::string f = info.dli_fname;
  return f.find(".so") != std::string::npos ? std::filesystem::path(f) : std::filesystem::path();
}

}  // namespace granum
