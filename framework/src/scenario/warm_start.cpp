// The bed of a warm start and its geometry check (see the header).
#include "granum/scenario/warm_start.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>

#include "granum/core/byte_stream.hpp"
#include "granum/diagnostics.hpp"

namespace granum {

namespace {

// The wall table without its material keys: what a bed's walls and the scenario's must share.
toml::table wall_geometry(const toml::table& wall) {
  toml::table out;
  for (const auto& [k, v] : wall) {
    const std::string_view key = k.str();
    if (key.size() >= 9 && key.substr(key.size() - 9) == "_material") continue;
    out.insert(k, v);
  }
  return out;
}

std::string show(const toml::node& n) {
  std::ostringstream o;
  if (const auto* t = n.as_table()) o << *t;
  else if (const auto* a = n.as_array()) o << *a;
  else n.visit([&](const auto& x) { o << x; });
  return o.str();
}

}  // namespace

std::optional<Bed> load_scenario_bed(const Scenario& sc) {
  if (!sc.start.has("bed")) return std::nullopt;
  std::filesystem::path file = sc.start.string("bed");
  if (file.is_relative()) file = sc.dir / file;
  Bed bed;
  try {
    bed = read_bed(file);
  } catch (const CheckpointError& e) {
    sc.start.fail("bed", e.what());
  }
  toml::table saved;
  try {
    saved = toml::parse(bed.resolved_scenario, std::string_view("bed"));
  } catch (const toml::parse_error&) {
    sc.start.fail("bed", file.string() + ": the scenario stored with the bed is unreadable");
  }
  const toml::table mine = toml::parse(sc.resolved_toml(), std::string_view("scenario"));
  // Walls: the same names, each with the same geometry and motion (materials may differ: that is what a
  // particle-material campaign varies).
  const toml::table* wa = saved["walls"].as_table();
  const toml::table* wb = mine["walls"].as_table();
  const toml::table none;
  if (!wa) wa = &none;
  if (!wb) wb = &none;
  for (const auto& [name, w] : *wb) {
    const toml::node* other = wa->get(name.str());
    if (!other || !other->is_table())
      sc.start.fail("bed", fmt::format("{}: the bed has no wall '{}': it was made in another vessel", file.string(),
                                       name.str()));
    const toml::table a = wall_geometry(*other->as_table()), b = wall_geometry(*w.as_table());
    if (a != b) {
      for (const auto& [k, v] : b) {
        const toml::node* ov = a.get(k.str());
        if (!ov || show(*ov) != show(v))
          sc.start.fail("bed", fmt::format("{}: walls.{}.{} is {} in the bed and {} here: a bed only starts runs of "
                                           "the same vessel (wall materials may differ)",
                                           file.string(), name.str(), k.str(), ov ? show(*ov) : "unset", show(v)));
      }
      sc.start.fail("bed", fmt::format("{}: walls.{} differs from the bed's", file.string(), name.str()));
    }
  }
  if (wa->size() != wb->size())
    sc.start.fail("bed", fmt::format("{}: the bed has {} walls, the scenario {}", file.string(), wa->size(), wb->size()));
  if (const auto* g = saved["simulation"]["gravity"].node(); g && show(*g) != show(*mine["simulation"]["gravity"].node()))
    sc.start.fail("bed", fmt::format("{}: gravity is {} in the bed and {} here", file.string(), show(*g),
                                     show(*mine["simulation"]["gravity"].node())));
  // Bodies: the inserters' counts, where they give one, are the bed's body count.
  long long count = 0;
  bool counted = false;
  for (const Instance& in : sc.inserters)
    if (in.params.has("count")) {
      count += in.params.integer("count");
      counted = true;
    }
  if (counted && static_cast<std::size_t>(count) != bed.bodies())
    sc.start.fail("bed", fmt::format("{}: the bed holds {} bodies, the scenario's inserters {}", file.string(),
                                     bed.bodies(), count));
  return bed;
}

}  // namespace granum
