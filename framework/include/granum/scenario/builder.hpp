#pragma once
// Builds the object graph of a validated scenario: every plugin object made by its factory, shape templates with
// their union-volume mass properties, and the cross-checks (materials referenced, interaction pairs present).
// `granum check` stops here; `granum run` hands the result to the engine.
#include <memory>
#include <string>
#include <vector>

#include "granum/api/sim_view.hpp"
#include "granum/scenario/scenario.hpp"

namespace granum {

struct BuiltScenario {
  std::vector<ShapeLibraryEntry> shapes;
  Owned<ContactModel> contact;  // the preset, or the composite of the slots
  std::vector<Owned<Wall>> walls;
  std::vector<std::string> wall_names;
  Owned<Integrator> integrator;
  std::vector<Owned<Inserter>> inserters;
  std::vector<std::string> inserter_names;
  std::vector<Owned<Observer>> observers;
  std::vector<std::string> observer_names;
};

// Throws ConfigError with every problem found.
GRANUM_API BuiltScenario build_scenario(Scenario& sc, Runtime& rt, spdlog::logger* log);

struct SimulationSetup;
// The engine's setup from a validated scenario and its built objects (moved out of `built`): what granum run, the
// benchmarks and the tests hand to Simulation. Logging, progress, output folder and checkpoints are the caller's.
GRANUM_API SimulationSetup make_simulation_setup(const Scenario& sc, BuiltScenario& built);

}  // namespace granum
