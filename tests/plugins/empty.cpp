// A plugin that registers nothing (OpenFOAM's "did not introduce any new entries" check).
#include "granum/plugin.hpp"

namespace {
void register_all(granum::Registrar&) {}
}  // namespace

GRANUM_PLUGIN(register_all, "granum_test_empty", "1.0", "registers nothing")
