// A plugin whose stamp claims another ABI: the loader must refuse it before calling register_all.
#include "granum/plugin.hpp"

namespace {
bool g_registered = false;
void register_all(granum::Registrar&) { g_registered = true; }
const granum::PluginDescriptor descriptor{GRANUM_ABI_VERSION + 998u, "granum=0.0.0;abi=999;gcc=1", "granum_test_bad_abi",
                                          "1.0", "wrong ABI", &register_all};
const granum::PluginDescriptor* entry() { return &descriptor; }
}  // namespace

BOOST_DLL_ALIAS(entry, granum_plugin_v1)
