#pragma once
// Shared by inserter/random and inserter/rain (header-only, compiled into each plugin; anonymous namespace so the
// two .so never share a symbol): the generator's classes, the domain box, uniform orientations, the realised class
// sequence (largest-remainder counts, seeded shuffle) and the bed report.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "granum/api/inserter.hpp"
#include "granum/diagnostics.hpp"
#include "granum/geometry/size_classes.hpp"
#include "granum/params.hpp"

namespace {
namespace ins {

using namespace granum;

// A uniform double in [0, 1) from 53 random bits (std::uniform_real_distribution is implementation-defined).
inline Real unit(std::mt19937_64& rng) { return static_cast<Real>(rng() >> 11) * 0x1.0p-53; }

// Uniformly distributed rotation (Shoemake 1992).
inline Quat random_orientation(std::mt19937_64& rng) {
  const Real u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
  const Real a = std::sqrt(1 - u1), b = std::sqrt(u1);
  Quat q(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2), b * std::sin(2 * kPi * u3), b * std::cos(2 * kPi * u3));
  return q.normalized();
}

struct Box {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Real volume() const { return (hi - lo).prod(); }
};

// The first wall with a drum-like frame (radius > 0), or the named one; nullptr when there is none.
inline const Wall* find_drum(const SimView& v, const std::string& name) {
  for (std::size_t k = 0; k < v.walls->size(); ++k) {
    const Wall* w = (*v.walls)[k];
    if (!name.empty()) {
      if ((*v.wall_names)[k] == name) return w;
      continue;
    }
    if (w->frame().radius > 0 && w->frame().length > 0) return w;
  }
  return nullptr;
}

// Axis-aligned bounding box of a finite cylinder.
inline Box cylinder_box(const Wall::Frame& f) {
  Box b;
  const Vec3 end = f.origin + f.length * f.axis;
  for (int i = 0; i < 3; ++i) {
    const Real ext = f.radius * std::sqrt(std::max<Real>(0, 1 - f.axis[i] * f.axis[i]));
    b.lo[i] = std::min(f.origin[i], end[i]) - ext;
    b.hi[i] = std::max(f.origin[i], end[i]) + ext;
  }
  return b;
}

struct Classes {
  std::string generator;
  std::vector<Index> ids;        // shape library indices
  std::vector<Real> fractions;
  Real mean_mass = 0, mean_volume = 0;
};

inline Classes generator_classes(InsertionTarget& t, const std::string& wanted, const std::string& who) {
  const SimView& v = t.view();
  Classes c;
  c.generator = wanted;
  if (c.generator.empty()) {
    std::vector<std::string> names;
    for (const auto& e : *v.shapes)
      if (std::find(names.begin(), names.end(), e.generator) == names.end()) names.push_back(e.generator);
    if (names.size() != 1)
      throw SimulationError(fmt::format("{}: {} shape generators defined; say which one with shape = \"NAME\"", who,
                                        names.size()));
    c.generator = names.front();
  }
  c.ids = t.classes_of(c.generator);
  if (c.ids.empty()) throw SimulationError(fmt::format("{}: no shape called \"{}\"", who, c.generator));
  Real fsum = 0;
  for (Index id : c.ids) fsum += (*v.shapes)[static_cast<std::size_t>(id)].fraction;
  for (Index id : c.ids) {
    const auto& e = (*v.shapes)[static_cast<std::size_t>(id)];
    c.fractions.push_back(e.fraction / fsum);
    c.mean_mass += e.fraction / fsum * e.mass;
    c.mean_volume += e.fraction / fsum * e.volume;
  }
  return c;
}

// Shape library indices of `n` bodies in the realised (largest-remainder, seeded-shuffle) order.
inline std::vector<Index> class_sequence(const Classes& c, std::size_t n, std::uint64_t seed) {
  const auto counts = largest_remainder_counts(c.fractions, n);
  const auto seq = shuffled_class_sequence(counts, seed);
  std::vector<Index> out;
  out.reserve(seq.size());
  for (auto k : seq) out.push_back(c.ids[k]);
  return out;
}

// Refuses, before anything is allocated for them, `n` bodies that cannot go into the drum: a class whose bounding
// sphere is wider than the drum, or a total solid volume above what the drum holds at random close packing (0.64).
// Either would otherwise run on with a pour that never ends (or an allocation of gigabytes for the insertion order).
inline void check_fits_drum(const Classes& c, std::size_t n, const SimView& v, const Wall::Frame& drum,
                            const SourceLocation& where, const std::string& key) {
  constexpr Real kRandomClosePacking = 0.64;
  for (Index id : c.ids) {
    const auto& e = (*v.shapes)[static_cast<std::size_t>(id)];
    Real reach = 0;
    for (std::size_t k = 0; k < e.shape.radii.size(); ++k)
      reach = std::max(reach, e.shape.offsets[k].norm() + e.shape.radii[k]);
    if (2 * reach > std::min(2 * drum.radius, drum.length))
      throw ConfigError(where, key,
                        fmt::format("a body of class '{}' is {:.4g} mm across and cannot fit the drum ({:.4g} mm "
                                    "diameter, {:.4g} mm long)",
                                    e.label, 2e3 * reach, 2e3 * drum.radius, 1e3 * drum.length));
  }
  const Real drum_volume = kPi * drum.radius * drum.radius * drum.length;
  const Real solid = static_cast<Real>(n) * c.mean_volume;
  if (solid > kRandomClosePacking * drum_volume)
    throw ConfigError(where, key,
                      fmt::format("{} bodies are {:.4g} L of solid, more than the drum holds ({:.4g} L of drum, at "
                                  "most {:.4g} L of grains at random close packing)",
                                  n, 1e3 * solid, 1e3 * drum_volume, 1e3 * kRandomClosePacking * drum_volume));
}

// Unit vector along gravity (down), or -z when gravity is zero.
inline Vec3 down(const SimView& v) { return v.gravity.norm() > 0 ? Vec3(v.gravity.normalized()) : Vec3(-Vec3::UnitZ()); }

inline std::uint64_t mix_seed(std::uint64_t seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the instance name: two inserters get different streams
  for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
  return seed ^ h;
}

inline ParamSpec spec_shape() {
  return ParamSpec::string("shape", "Name of the [shapes.NAME] entry to insert (may be omitted when there is one)").opt().names_a("shapes");
}

}  // namespace ins
}  // namespace
