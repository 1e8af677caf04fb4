#pragma once
// The DEM engine: spheres and rigid multi-sphere bodies, linked-cell grid + Verlet list with skin, a persistent
// contact list with per-contact history slabs (carried over neighbour rebuilds), batched contact models, walls,
// a fixed-order force reduction (results bitwise identical for any thread count) and pluggable integrators.
// framework/src/engine/README.md describes the data flow.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "granum/api/contact_model.hpp"
#include "granum/api/inserter.hpp"
#include "granum/api/integrator.hpp"
#include "granum/api/materials.hpp"
#include "granum/api/observer.hpp"
#include "granum/api/sim_view.hpp"
#include "granum/api/wall.hpp"
#include "granum/core/byte_stream.hpp"
#include "granum/engine/bed.hpp"
#include "granum/export.hpp"
#include "granum/owned.hpp"

namespace spdlog { class logger; }

namespace granum {

struct Progress {
  Real time = 0;          // simulated time, s
  Real end_time = 0;      // simulated time at which run() stops
  long long step = 0;
  double steps_per_s = 0; // wall-clock rate since run() started
  double eta_s = 0;       // wall-clock seconds left
  long long n_contacts = 0;
};

// Instability detection: every `every` steps, and before every checkpoint, the engine checks for
// non-finite state, a body outside the domain, an overlap deeper than `max_overlap_fraction` of the sphere radius,
// and a kinetic-energy jump; a failed check throws SimulationError naming the step, the body, its position and the
// likely cause, so no checkpoint of a broken state is ever written.
struct HealthChecks {
  long long every = 1000;             // steps between checks; 0 = off
  Real max_overlap_fraction = 1.0;    // of the smaller radius (of the sphere for wall contacts): at 1 the smaller
                                      // centre reaches the other surface and the contact normal means nothing
  Real energy_jump = 100;             // kinetic energy may not grow by more than this factor between two checks ...
  // ... beyond the energy the whole bed would gain falling the domain's diagonal (so a settled bed set in motion
  // never trips it)
  Real domain_margin = 0.25;          // the domain: bounding box of the walls and the initial bed, grown by this
                                      // fraction of its diagonal on every side; no walls = no domain check
};

class Simulation;

struct SimulationSetup {
  MaterialTable materials;
  InteractionTable interactions;
  // Shape classes. Give `shape` (sphere centres in any frame + radii), `material`, `generator`, `label`,
  // `fraction`; when `mass` == 0 the engine computes volume, mass, COM and principal inertia from the UNION of the
  // spheres (granum/geometry/mass_properties.hpp) with the material's density, and recentres `shape` onto the COM
  // and the principal axes. Entries with mass > 0 are taken as already recentred.
  std::vector<ShapeLibraryEntry> shapes;
  Owned<ContactModel> contact;
  std::vector<Owned<Wall>> walls;
  std::vector<std::string> wall_names;
  Owned<Integrator> integrator;  // null = velocity Verlet
  std::vector<Owned<Observer>> observers;
  std::vector<std::string> observer_names;
  std::vector<Owned<Inserter>> inserters;
  std::vector<std::string> inserter_names;
  Real dt = 0;                    // fixed step, s (used when dt_rayleigh_fraction == 0)
  Real dt_rayleigh_fraction = 0;  // > 0: dt = fraction * Rayleigh time of the smallest sphere ("rayleigh:0.30")
  Real duration = 0;              // simulated time run() advances, s (with stop_when_observed: the most it advances)
  // duration = "auto": run() ends at the first observer step after which an observer reports RunNeed::done and
  // none RunNeed::more (Observer::run_need), so no simulated second is spent once the answer is known.
  bool stop_when_observed = false;
  Vec3 gravity = Vec3(0, 0, -9.81);
  std::uint64_t seed = 0;
  int threads = 1;                // 0 = OpenMP default
  Real skin = 0;                  // Verlet skin, m; 0 = 0.2 x smallest sphere diameter
  Real cell_size = 0;             // linked-cell edge, m; 0 = largest sphere diameter + skin
  // Every this many neighbour rebuilds (from the first), bodies are renumbered in the order of the linked cells, so
  // that neighbours in space are neighbours in memory (a randomly inserted bed runs at half speed otherwise). Body
  // indices into state() then change; BodyArrays::id does not. 0 = never (the order bodies were added in stays).
  int reorder_every = 0;
  // Smaller systems are not renumbered: their arrays stay in the caches anyway (4096 spheres with their neighbour
  // slots are about the size of one core's 1 MiB L2), and a renumbering changes the rounding of their sums.
  std::size_t reorder_min_spheres = 4096;
  std::filesystem::path output_dir;
  spdlog::logger* log = nullptr;
  std::function<void(const Progress&)> progress;  // called about every progress_interval_s of wall clock
  Real progress_interval_s = 10;
  Real hertz_reference_speed = 1.0;  // m/s, for the logged Hertz collision-time estimate
  int contact_chunk = 2048;          // contacts per batch / thread chunk
  HealthChecks checks;
  // Called at step boundaries of settling and of run() every `checkpoint_interval` of simulated time (rounded to
  // whole steps; after the observers of that step and after the health check passed) with the simulation, for
  // granum/engine/checkpoint.hpp to save. 0 = never.
  Real checkpoint_interval = 0;
  std::function<void(const Simulation&)> checkpoint;
};

struct Energies {
  Real translational = 0;  // sum 1/2 m v^2
  Real rotational = 0;     // sum 1/2 L . omega
  Real elastic = 0;        // stored in the contact springs at the last force evaluation (ContactOut::energy)
  Real total() const { return translational + rotational; }  // kinetic
  Real mechanical() const { return total() + elastic; }       // kinetic + elastic (no gravity potential)
};


class GRANUM_API Simulation final : public InsertionTarget {
 public:
  // Validates the setup (ConfigError): a contact model, materials of the shapes, dt (> 0, <= Rayleigh time), and
  // calls contact->prepare(). Logs the Rayleigh and Hertz time estimates.
  explicit Simulation(SimulationSetup setup);
  ~Simulation() override;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- InsertionTarget
  const SimView& view() const override;
  std::vector<Index> classes_of(const std::string& generator) const override;
  Index add_body(Index shape, const Vec3& x, const Quat& q, const Vec3& v) override;
  void set_spin(Index body, const Vec3& omega) override;
  bool is_free(Index shape, const Vec3& x, const Quat& q) const override;

  // Runs every inserter once, then settles (steps, time advancing) until the kinetic energy per body is below the
  // largest Inserter::settle_energy_per_body() or max_settle_time() has passed.
  void insert_initial();
  // One time step (inserters that are active() insert first).
  void step();
  void steps(long long n);
  // Rebuilds the neighbour and wall-candidate lists now (sphere positions from the bodies, history carried over as at
  // any rebuild); for benchmarks and tests. Results stay valid: a rebuild never changes physics.
  void rebuild_neighbours();
  // Advances `duration` of simulated time from now, calling observers (on_start, every N steps, on_finish) and the
  // progress callback. Throws SimulationError on non-finite state.
  void run();
  // True while an inserter still places bodies (a rain pour that goes on into the run).
  bool pouring() const;
  // Observer results keyed "<observer name>.<key>".
  std::map<std::string, Real> results() const;
  // Failure messages of observers ("<name>: message"); empty = all checks passed.
  std::vector<std::string> failures() const;

  // --- checkpoints: the complete dynamic state (bodies, spheres, neighbour and contact lists with history, the
  // RNG, the run's phase and step counters, every observer's and inserter's state). load_state() needs a Simulation
  // built from the same scenario; after it, insert_initial() and run() continue where the saved run was, and the
  // run ends bit for bit as the uninterrupted one (the contact list is restored, not rebuilt, so every sum is
  // taken in the same order).
  void save_state(ByteWriter& out) const;
  void load_state(ByteReader& in);
  // --- warm starts (granum/engine/bed.hpp): the bodies of a saved state, parsed without building a simulation.
  static Bed parse_bed(std::string_view state);
  // Puts the bed's bodies into this (empty) simulation: shape classes, poses, velocities and angular momenta, the
  // time and step; the contact lists are rebuilt, without history. Inserters do not run after it. insert_initial()
  // then runs `settle_time` seconds (observers not yet started) so the bed adapts to this scenario's parameters.
  // `perturb_speed` > 0 adds to every body a velocity of that size in a direction drawn from the scenario's seed:
  // without it every run from one bed is the same run bit for bit whatever its seed (a warm start draws no other
  // random number), and repeated design points would show no scatter at all.
  // Throws CheckpointError when the bed's shape classes or sphere layout differ from this scenario's.
  void start_from_bed(const Bed& bed, Real settle_time, Real perturb_speed = 0);
  // FNV-1a hash of the bodies' positions, orientations, velocities and angular momenta plus time and step: two
  // runs with the same digest ended in the same state bit for bit.
  std::uint64_t state_digest() const;
  // Runs the instability checks now (throws SimulationError).
  void check_health() const;
  // Bytes held by the engine's arrays (vector capacities), by item, for memory budgets (benchmarks/drum_spheres).
  std::map<std::string, std::size_t> memory_bytes() const;

  // --- state
  // Body k of the arrays is body state().bodies.id[k]; with SimulationSetup::reorder_every > 0 a neighbour rebuild
  // may renumber the arrays (add_body's return value is the id).
  const ParticleState& state() const;
  // Sets the velocity and angular velocity (world) of the body at index `body` of state(); for tests and inserters.
  void set_body_velocity(Index body, const Vec3& v, const Vec3& omega);
  Real time() const;
  int threads() const;  // the threads a step uses
  long long step_count() const;
  Real dt() const;
  Real rayleigh_time() const;  // of the smallest sphere
  Real skin() const;
  Energies energies() const;
  long long n_contacts() const;       // touching sphere-sphere contacts at the last force evaluation
  long long n_wall_contacts() const;  // touching sphere-wall contacts
  long long n_neighbour_pairs() const;
  long long n_rebuilds() const;
  const std::vector<int>& contact_count() const;  // per sphere
  std::vector<ContactRecord> contacts() const;
  const std::vector<ShapeLibraryEntry>& shapes() const;
  const MaterialTable& materials() const;
  const std::vector<const Wall*>& walls() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
};

}  // namespace granum
