#pragma once
// What observers and inserters see of a running simulation.
#include <filesystem>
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
};

}  // namespace granum
