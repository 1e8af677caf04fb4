#include "granum/registry/plugin_isa.hpp"

#include <cstdlib>
#include <string>

#include "granum/diagnostics.hpp"

namespace granum {

const char* to_string(PluginIsa isa) { return isa == PluginIsa::avx2 ? "avx2" : "baseline"; }

PluginIsa cpu_plugin_isa() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (__builtin_cpu_supports("avx2")) return PluginIsa::avx2;
#endif
  return PluginIsa::baseline;
}

PluginIsa requested_plugin_isa() {
  const char* env = std::getenv("GRANUM_ISA");
  const std::string v = env ? env : "";
  if (v.empty() || v == "auto") return cpu_plugin_isa();
  if (v == "baseline") return PluginIsa::baseline;
  if (v == "avx2") {
    if (cpu_plugin_isa() != PluginIsa::avx2)
      throw PluginError("GRANUM_ISA=avx2, but this CPU has no AVX2: unset GRANUM_ISA or set it to baseline");
    return PluginIsa::avx2;
  }
  throw PluginError("GRANUM_ISA='" + v + "': expected auto (the default: the widest this CPU runs), baseline or avx2");
}

std::filesystem::path plugin_isa_variant(const std::filesystem::path& file, PluginIsa isa) {
  if (isa == PluginIsa::baseline) return file;
  const std::filesystem::path variant = file.parent_path() / (std::string("isa-") + to_string(isa)) / file.filename();
  std::error_code ec;
  return std::filesystem::is_regular_file(variant, ec) ? variant : file;
}

}  // namespace granum
