#pragma once
// Which build of a plugin library to load: the baseline (x86-64 SSE2, what runs everywhere) or a copy of the same
// source built for a wider vector ISA, installed beside it as <dir>/isa-<isa>/<same file name> (granum_add_plugin
// ... ISA_VARIANTS avx2). glibc-hwcaps' idea (engine/build_isa.hpp uses glibc-hwcaps itself for libgranum), for
// plugins, which are opened by their path and so are not looked up in glibc-hwcaps/ subdirectories.
//
// Why only AVX2, and why it changes no result: the contact laws' lanes (kernels/lanes.hpp) are 4 doubles, two SSE2
// registers or one AVX2 register, so an AVX2 build issues half the instructions for the same operations. The
// variant is compiled without FMA (-mno-fma -ffp-contract=off): every product, sum, quotient and square root is
// then the same IEEE operation in the same order as in the baseline build, and the results are the same bits
// (tests/integration/test_plugin_isa.cpp checks it contact by contact and on a drum's state). Fused multiply-adds
// would round differently and make a result depend on the machine it ran on.
#include <filesystem>
#include <string>

#include "granum/export.hpp"

namespace granum {

enum class PluginIsa { baseline, avx2 };

GRANUM_API const char* to_string(PluginIsa isa);

// The widest variant this CPU runs.
GRANUM_API PluginIsa cpu_plugin_isa();

// From $GRANUM_ISA: unset, empty or "auto" -> cpu_plugin_isa(); "baseline"; "avx2" (PluginError when this CPU has
// no AVX2). Anything else is a PluginError that lists the accepted values.
GRANUM_API PluginIsa requested_plugin_isa();

// The file to load for `file` under `isa`: <dir>/isa-<isa>/<file name> when that exists, else `file` itself (a
// plugin built without variants, or the baseline asked for).
GRANUM_API std::filesystem::path plugin_isa_variant(const std::filesystem::path& file, PluginIsa isa);

}  // namespace granum
