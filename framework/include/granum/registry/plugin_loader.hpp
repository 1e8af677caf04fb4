#pragma once
// Loads plugin libraries with Boost.DLL and registers their factories. In order (ARCHITECTURE.md §2):
// open with rtld_now|rtld_local -> find `granum_plugin_v1` -> compare the ABI stamp field by field BEFORE any C++
// object crosses -> call register_all -> require that the registry grew. Libraries stay loaded for the process.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granum/registry.hpp"
#include "granum/registry/plugin_isa.hpp"

namespace granum {

class GRANUM_API PluginLibrary {
 public:
  virtual ~PluginLibrary();
  virtual const std::filesystem::path& path() const = 0;
  virtual const PluginDescriptor& descriptor() const = 0;
};

class GRANUM_API PluginLoader {
 public:
  explicit PluginLoader(Registry& registry) : registry_(registry) {}

  // Directories searched, in order (scenario [plugins] paths first, then GRANUM_PLUGIN_PATH, then the install dir).
  void add_search_dir(const std::filesystem::path& dir);
  // Scenario-local directories are searched before everything else.
  void add_search_dir_front(const std::filesystem::path& dir);
  const std::vector<std::filesystem::path>& search_dirs() const { return dirs_; }
  // Appends the directories listed in $GRANUM_PLUGIN_PATH (colon separated).
  void add_env_search_dirs();

  // Which build of a library load() opens when it has ISA variants (registry/plugin_isa.hpp): set_isa(), else
  // $GRANUM_ISA, else the widest this CPU runs. Throws PluginError for a bad $GRANUM_ISA.
  void set_isa(PluginIsa isa) { isa_ = isa; }
  PluginIsa isa();

  // Loads one library file (its ISA variant when there is one) and registers it (no-op if this loader already
  // registered it). Throws PluginError.
  std::shared_ptr<const PluginLibrary> load(const std::filesystem::path& file);
  // Makes sure (kind, name) is registered: tries the conventional file granum_<kind>_<name>.so first, then every
  // plugin file in the search path. Returns false when nothing provides it.
  bool ensure(Kind kind, const std::string& name);
  // Loads every plugin found in the search path (for `granum plugins`). Libraries that fail are reported in
  // `errors` and skipped.
  void load_all(std::vector<std::string>* errors = nullptr);
  // Candidate plugin files (granum_*.so) in the search path.
  std::vector<std::filesystem::path> discover() const;
  const std::vector<std::shared_ptr<const PluginLibrary>>& libraries() const { return loaded_; }
  // Libraries that failed to load while ensure() scanned the search path.
  const std::vector<std::string>& scan_errors() const { return scan_errors_; }

 private:
  Registry& registry_;
  std::vector<std::filesystem::path> dirs_;
  std::vector<std::shared_ptr<const PluginLibrary>> loaded_;
  std::vector<std::filesystem::path> loaded_paths_;
  std::vector<std::string> scan_errors_;
  std::optional<PluginIsa> isa_;
};

}  // namespace granum
