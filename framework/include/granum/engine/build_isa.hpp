#pragma once
// Which build of the engine this process runs: "avx2" in lib/glibc-hwcaps/x86-64-v3/libgranum.so.0, the copy whose
// engine module is compiled for AVX2 without FMA (same bits; the dynamic loader picks it on such CPUs, and
// GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 makes it take the baseline), else "baseline"; and the library file that
// holds it (empty when the engine is linked statically, as in the unit tests).
#include <filesystem>

#include "granum/export.hpp"

namespace granum {

GRANUM_API const char* engine_isa();
GRANUM_API std::filesystem::path engine_library_path();

}  // namespace granum
