#include "scenario/material_library.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <string>
#include <vector>

#include "granum/params.hpp"

namespace granum {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> library_names(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

void expand_material_library(toml::table& merged, const fs::path& share_dir, const OverrideMap& ov,
                             Diagnostics& diags) {
  auto* materials = merged["materials"].as_table();
  if (!materials) return;
  const fs::path dir = share_dir / "materials";
  std::vector<std::string> known;  // listed once, when the first `from` is met
  for (auto&& [k, v] : *materials) {
    auto* t = v.as_table();
    if (!t || !t->contains("from")) continue;
    const std::string path = "materials." + std::string(k.str()) + ".from";
    const toml::node& from = *t->get("from");
    const SourceLocation where = location_of(from, path, &ov);
    const auto name = from.value_exact<std::string>();
    if (!name) {
      diags.error(where, path, "expected the name of a shipped material (string)");
      continue;
    }
    if (known.empty()) known = library_names(dir);
    if (std::find(known.begin(), known.end(), *name) == known.end()) {
      std::vector<std::string> notes;
      if (const std::string m = closest_match(*name, known); !m.empty()) notes.push_back("did you mean \"" + m + "\"?");
      diags.error(where, path,
                  fmt::format("no shipped material \"{}\" in {} (there are: {})", *name, dir.string(), fmt::join(known, ", ")),
                  notes);
      continue;
    }
    toml::table lib;
    try {
      lib = toml::parse_file((dir / (*name + ".toml")).string());
    } catch (const toml::parse_error& e) {
      diags.error(where, path, fmt::format("the shipped material file cannot be read: {}", e.description()));
      continue;
    }
    for (auto&& [lk, lv] : lib) {
      if (lk.str() == "name" || t->contains(lk.str())) continue;  // the scenario's own keys win
      t->insert(lk, lv);
    }
    t->erase("from");
  }
}

}  // namespace granum
