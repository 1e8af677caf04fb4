#pragma once
// A Runtime owns the plugin registry and the loader. Objects made from it hold their libraries (Owned<I>), so
// destroying a Simulation and then the Runtime, in either order, is safe.
#include <filesystem>
#include <vector>

#include "granum/registry.hpp"
#include "granum/registry/plugin_loader.hpp"

namespace granum {

class GRANUM_API Runtime {
 public:
  // Searches `plugin_dirs` (after $GRANUM_PLUGIN_PATH) for plugins.
  explicit Runtime(std::vector<std::filesystem::path> plugin_dirs = {});
  Registry& registry() { return registry_; }
  const Registry& registry() const { return registry_; }
  PluginLoader& loader() { return loader_; }
  std::filesystem::path share_dir;  // Granum's share/ folder (seed classes, materials)

 private:
  Registry registry_;
  PluginLoader loader_;
};

}  // namespace granum
