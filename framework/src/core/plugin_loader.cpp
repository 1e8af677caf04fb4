// The only file that talks to Boost.DLL (ARCHITECTURE.md pitfall 8): shared_library, has, get_alias.
#include "granum/registry/plugin_loader.hpp"

#include <dlfcn.h>

#include <boost/core/demangle.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>

namespace granum {

PluginLibrary::~PluginLibrary() = default;

namespace fs = std::filesystem;

namespace {

class DllLibrary final : public PluginLibrary {
 public:
  DllLibrary(fs::path p, boost::dll::shared_library lib, const PluginDescriptor* d)
      : path_(std::move(p)), lib_(std::move(lib)), desc_(d) {}
  const fs::path& path() const override { return path_; }
  const PluginDescriptor& descriptor() const override { return *desc_; }

 private:
  fs::path path_;
  boost::dll::shared_library lib_;
  const PluginDescriptor* desc_;
};

// dlerror text with mangled C++ symbols demangled ("undefined symbol: _ZTI…" is unreadable otherwise).
std::string dl_error_text(const fs::path& file) {
  void* h = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (h) {
    ::dlclose(h);
    return "unknown error";
  }
  std::string msg = ::dlerror();
  const std::string marker = "undefined symbol: ";
  if (auto pos = msg.find(marker); pos != std::string::npos) {
    const auto start = pos + marker.size();
    auto end = msg.find_first_of(" \t\n", start);
    const std::string sym = msg.substr(start, end == std::string::npos ? std::string::npos : end - start);
    msg += " (" + boost::core::demangle(sym.c_str()) + ")";
  }
  return msg;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

// Process-wide cache: a library once loaded stays loaded until exit (no unloading under live objects), and a
// second Registry (e.g. another test case) reuses the mapping but registers its factories again.
std::mutex& cache_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::shared_ptr<const PluginLibrary>>& cache() {
  static auto* c = new std::map<std::string, std::shared_ptr<const PluginLibrary>>();  // never destroyed
  return *c;
}

std::shared_ptr<const PluginLibrary> open_library(const fs::path& file) {
  std::error_code fec;
  const fs::path canon = fs::weakly_canonical(file, fec);
  const std::string key = (fec ? file : canon).string();
  std::lock_guard lock(cache_mutex());
  if (auto it = cache().find(key); it != cache().end()) return it->second;

  if (!fs::exists(file)) throw PluginError(file.string() + ": plugin library not found");
  boost::dll::shared_library lib;
  boost::system::error_code ec;
  lib.load(boost::dll::fs::path(file.string()), ec,
           boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  if (ec || !lib.is_loaded()) {
    throw PluginError(file.string() + ": cannot load plugin library: " + dl_error_text(file));
  }
  if (!lib.has("granum_plugin_v1")) {
    throw PluginError(file.string() +
                      ": not a Granum plugin: it has no entry point `granum_plugin_v1` (define one with "
                      "GRANUM_PLUGIN(register_fn, name, version, description))");
  }
  using EntryFn = const PluginDescriptor*();
  const PluginDescriptor* d = lib.get_alias<EntryFn>("granum_plugin_v1")();
  if (!d) throw PluginError(file.string() + ": entry point `granum_plugin_v1` returned no descriptor");

  // Compare the ABI stamp before anything else of the plugin runs.
  if (d->abi_version != GRANUM_ABI_VERSION || !d->abi_tag || std::strcmp(d->abi_tag, core_abi_tag()) != 0) {
    std::ostringstream msg;
    msg << file.string() << ": plugin built for another Granum ABI (plugin ABI " << d->abi_version << ", core "
        << GRANUM_ABI_VERSION << ")";
    const auto theirs = split(d->abi_tag ? d->abi_tag : "", ';');
    const auto ours = split(core_abi_tag(), ';');
    for (const auto& o : ours) {
      const auto name = o.substr(0, o.find('='));
      std::string t = "<missing>";
      for (const auto& x : theirs)
        if (x.substr(0, x.find('=')) == name) t = x;
      if (t != o) msg << "; " << name << ": plugin has '" << t << "', core has '" << o << "'";
    }
    msg << ". Rebuild the plugin against this Granum.";
    throw PluginError(msg.str());
  }
  if (!d->register_all) throw PluginError(file.string() + ": descriptor has no register_all function");
  auto p = std::make_shared<DllLibrary>(file, std::move(lib), d);
  cache()[key] = p;
  return p;
}

bool looks_like_plugin(const fs::path& p) {
  const auto name = p.filename().string();
  return name.rfind("granum_", 0) == 0 && p.extension() == ".so";
}

}  // namespace

void PluginLoader::add_search_dir(const fs::path& dir) {
  for (const auto& d : dirs_)
    if (d == dir) return;
  dirs_.push_back(dir);
}

void PluginLoader::add_search_dir_front(const fs::path& dir) {
  dirs_.erase(std::remove(dirs_.begin(), dirs_.end(), dir), dirs_.end());
  dirs_.insert(dirs_.begin(), dir);
}

void PluginLoader::add_env_search_dirs() {
  if (const char* env = std::getenv("GRANUM_PLUGIN_PATH")) {
    for (const auto& d : split(env, ':'))
      if (!d.empty()) add_search_dir(d);
  }
}

PluginIsa PluginLoader::isa() {
  if (!isa_) isa_ = requested_plugin_isa();
  return *isa_;
}

std::shared_ptr<const PluginLibrary> PluginLoader::load(const fs::path& requested) {
  const fs::path file = plugin_isa_variant(requested, isa());
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(file, ec);
  for (std::size_t i = 0; i < loaded_paths_.size(); ++i)
    if (loaded_paths_[i] == canon) return loaded_[i];
  auto lib = open_library(file);
  const std::size_t before = registry_.size();
  registry_.set_origin(lib, file.string());
  try {
    lib->descriptor().register_all(registry_);
  } catch (...) {
    registry_.set_origin(nullptr, "<builtin>");
    throw;
  }
  registry_.set_origin(nullptr, "<builtin>");
  if (registry_.size() == before) {
    throw PluginError(file.string() + ": plugin '" + lib->descriptor().name + "' registered nothing");
  }
  loaded_.push_back(lib);
  loaded_paths_.push_back(canon);
  return lib;
}

std::vector<fs::path> PluginLoader::discover() const {
  std::vector<fs::path> out;
  for (const auto& d : dirs_) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> here;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.is_regular_file() && looks_like_plugin(e.path())) here.push_back(e.path());
    std::sort(here.begin(), here.end());  // deterministic order
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

bool PluginLoader::ensure(Kind kind, const std::string& name) {
  if (registry_.find(kind, name)) return true;
  // Conventional file names first: granum_<kind>_<name>.so, with a slot prefix "rolling/cdt" -> "cdt" and
  // "rolling_cdt".
  std::vector<std::string> stems;
  std::string bare = name, joined = name;
  if (auto pos = name.find('/'); pos != std::string::npos) {
    bare = name.substr(pos + 1);
    joined = name.substr(0, pos) + "_" + bare;
  }
  stems.push_back(std::string("granum_") + to_string(kind) + "_" + bare + ".so");
  stems.push_back(std::string("granum_") + to_string(kind) + "_" + joined + ".so");
  for (const auto& d : dirs_) {
    for (const auto& s : stems) {
      std::error_code ec;
      if (fs::exists(d / s, ec)) {
        load(d / s);
        if (registry_.find(kind, name)) return true;
      }
    }
  }
  // Fall back to every plugin of that kind, then every plugin.
  const std::string prefix = std::string("granum_") + to_string(kind) + "_";
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& f : discover()) {
      if (pass == 0 && f.filename().string().rfind(prefix, 0) != 0) continue;
      try {
        load(f);
      } catch (const PluginError& e) {
        // A broken library elsewhere in the path must not hide the plugin asked for; report it if nothing is found.
        if (std::find(scan_errors_.begin(), scan_errors_.end(), e.what()) == scan_errors_.end())
          scan_errors_.push_back(e.what());
        continue;
      }
      if (registry_.find(kind, name)) return true;
    }
  }
  return false;
}

void PluginLoader::load_all(std::vector<std::string>* errors) {
  for (const auto& f : discover()) {
    try {
      load(f);
    } catch (const std::exception& e) {
      if (!errors) throw;
      errors->push_back(e.what());
    }
  }
}

}  // namespace granum
