#pragma once
// Warm starts: a bed is the bodies of a saved state — positions, orientations, velocities and angular momenta, and
// the simulated time, which fixes where every moving wall is (the drum's angle). Any checkpoint of a run is a bed;
// `[start] save_bed = true` also writes one when pouring and settling end (RUN/bed.gck).
//
// A simulation started from a bed takes everything else from its own scenario: the materials, the interaction
// parameters (friction, rolling friction, restitution), the wall materials. The bed's contact history (tangential
// springs, rolling springs) is dropped, not carried: each spring was stretched and capped under the bed's own
// friction, so it is not a state of the new model; a fresh spring rebuilds within one contact duration (tens of
// microseconds at the paper's stiffness), far below the settling time a warm start runs anyway.
#include <filesystem>
#include <string>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/export.hpp"

namespace granum {

struct Bed {
  std::filesystem::path file;
  std::string resolved_scenario;  // the scenario of the run that wrote it (for the geometry comparison)
  long long step = 0;
  Real time = 0;                  // s; the walls' motion continues from here
  int phase = 0;                  // the run's phase when saved (0 nothing inserted, 1 settling, 2+ settled)
  std::size_t shape_classes = 0;
  std::vector<Index> shape;       // per body, in the saved order
  std::vector<Vec3> x, v, L, omega;
  std::vector<Quat> q;
  std::vector<Real> sphere_radius;  // per sphere, bodies in order: the shape catalogue must give the same
  std::size_t bodies() const { return x.size(); }
};

// Reads the bodies out of a checkpoint file (CRC, magic and format checked as for a restart; the Granum version may
// differ, the state layout may not). Throws CheckpointError naming the file and what is wrong.
GRANUM_API Bed read_bed(const std::filesystem::path& file);

struct ShapeLibraryEntry;
// Empty when the bed's bodies fit these shape classes (their count, and each body's sphere radii in order);
// otherwise what differs. Simulation::start_from_bed makes the same check.
GRANUM_API std::string bed_shape_mismatch(const Bed& bed, const std::vector<ShapeLibraryEntry>& shapes);

}  // namespace granum
