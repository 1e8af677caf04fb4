#pragma once
// What observers and inserters see of a running simulation.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "granum/api/materials.hpp"
#include "granum/api/shape_generator.hpp"
#include "granum/api/state.hpp"
#include "granum/api/wall.hpp"

namespace spdlog { class logger; }

namespace granum {

struct ShapeLibraryEntry {
  std::string generator;     // name of the [[shapes]] entry
  std::string label;         // class label
  Index material = -1;
  ShapeTemplate shape;       // recentred: COM at origin, principal axes = body axes
  Real mass = 0, volume = 0;
  Vec3 inertia = Vec3::Zero();  // principal moments
  Real fraction = 1;         // number fraction within its generator
};

// One touching contact at the last force evaluation (observers, tests, output).
struct ContactRecord {
  Index i = -1;        // sphere
  Index j = -1;        // sphere, or -1 for a wall contact
  Index wall = -1;     // wall index for wall contacts
  Index feature = -1;  // wall feature (drum part, triangle)
  Vec3 force = Vec3::Zero();     // on i
  Vec3 torque_i = Vec3::Zero(), torque_j = Vec3::Zero();
  Real overlap = 0;
  Vec3 normal = Vec3::Zero();
  std::vector<Real> history;
};

struct SimView {
  const ParticleState* state = nullptr;
  const std::vector<const Wall*>* walls = nullptr;
  const std::vector<std::string>* wall_names = nullptr;
  const MaterialTable* materials = nullptr;
  const std::vector<ShapeLibraryEntry>* shapes = nullptr;
  const std::vector<int>* contact_count = nullptr;  // contacts per sphere at the last force evaluation
  Real time = 0;
  Real dt = 0;
  long long step = 0;
  Vec3 gravity = Vec3(0, 0, -9.81);
  std::filesystem::path output_dir;  // empty: write nothing
  spdlog::logger* log = nullptr;
  // Energies at the last step (J): translational + rotational kinetic, elastic (approximate), contact count.
  Real kinetic_energy = 0, rotational_energy = 0, elastic_energy = 0;
  long long n_contacts = 0, n_wall_contacts = 0;
  // An inserter still places bodies: the bed is being poured, and a measurement of it means nothing yet.
  bool pouring = false;
  // The touching contacts at the last force evaluation, gathered when called (O(contacts): for observers that sample
  // now and then, not every step). Sphere indices are those of *state.
  std::function<std::vector<ContactRecord>()> contacts;
};

}  // namespace granum
