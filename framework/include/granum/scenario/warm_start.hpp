#pragma once
// Warm starts of a scenario: the bed named by `[start] bed` (or `granum run --bed FILE`), read and checked against
// the scenario it is to start (granum/engine/bed.hpp says what a bed carries and what it drops).
#include <optional>

#include "granum/engine/bed.hpp"
#include "granum/scenario/scenario.hpp"

namespace granum {

// The scenario's bed, or nothing when `[start] bed` is not set. The bed must come from a run with the same walls
// (every wall parameter but its materials), the same gravity and, where the scenario's inserters give a `count`, the
// same number of bodies; its shape classes and sphere layout are checked when the simulation takes it
// (Simulation::start_from_bed). Throws ConfigError located at `start.bed` (the scenario line, or the --set / --bed
// on the command line) for an unreadable bed or a mismatch.
GRANUM_API std::optional<Bed> load_scenario_bed(const Scenario& sc);

}  // namespace granum
