// Reader of share/seeds/*.toml (size classes of a seed variety).
#include "granum/geometry/seed_catalogue.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

namespace granum {
namespace {

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

// A TOML number: float, or integer (5 mm is as valid as 5.0 mm); anything else is an error.
Real number(const toml::node* node, std::string_view source, const std::string& key) {
  if (!node) fail(source, "missing key '" + key + "'");
  if (auto d = node->value_exact<double>()) return *d;
  if (auto i = node->value_exact<std::int64_t>()) return static_cast<Real>(*i);
  fail(source, "key '" + key + "' must be a number");
}

}  // namespace

SeedCatalogue parse_seed_catalogue(std::string_view text, std::string_view source) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " (line " << e.source().begin.line << ")";
    fail(source, os.str());
  }
  SeedCatalogue cat;
  if (auto s = tbl["name"].value_exact<std::string>()) cat.name = *s;
  else fail(source, "missing string key 'name'");
  if (auto s = tbl["material"].value_exact<std::string>()) cat.material = *s;
  if (const toml::array* red = tbl["diameter_reductions_mm"].as_array()) {
    for (std::size_t i = 0; i < red->size(); ++i)
      cat.diameter_reductions.push_back(
          number(red->get(i), source, "diameter_reductions_mm[" + std::to_string(i) + "]") * 1e-3);
  } else {
    fail(source, "missing array 'diameter_reductions_mm'");
  }
  const toml::array* classes = tbl["class"].as_array();
  if (!classes || classes->empty()) fail(source, "no [[class]] tables");
  Real sum = 0;
  for (std::size_t i = 0; i < classes->size(); ++i) {
    const toml::table* c = (*classes)[i].as_table();
    if (!c) fail(source, "class entry " + std::to_string(i) + " is not a table");
    const std::string where = "class[" + std::to_string(i) + "].";
    SeedClass sc;
    if (const toml::node* id = c->get("id")) {
      auto idv = id->value_exact<std::int64_t>();
      if (!idv) fail(source, where + "id must be an integer");
      sc.id = static_cast<int>(*idv);
    } else {
      sc.id = static_cast<int>(i + 1);
    }
    sc.length = number(c->get("length_mm"), source, where + "length_mm") * 1e-3;
    sc.width = number(c->get("width_mm"), source, where + "width_mm") * 1e-3;
    sc.fraction = number(c->get("fraction"), source, where + "fraction");
    if (!(sc.length > 0) || !(sc.width > 0) || !(sc.fraction >= 0))
      fail(source, where + ": length/width must be > 0 and fraction >= 0");
    sum += sc.fraction;
    cat.classes.push_back(sc);
  }
  if (std::abs(sum - 1.0) > 1e-6) fail(source, "class fractions sum to " + std::to_string(sum) + ", not 1");
  return cat;
}

SeedCatalogue read_seed_catalogue(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open seed catalogue");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_seed_catalogue(os.str(), path.string());
}

}  // namespace granum
