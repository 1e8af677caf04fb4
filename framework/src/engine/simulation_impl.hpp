#pragma once
// The engine's private state (Simulation::Impl), shared by the files of framework/src/engine that implement it:
// simulation.cpp (setup, neighbours, forces, stepping), simulation_state.cpp (checkpoint state, digest) and
// health_check.cpp (instability detection). Not installed: plugins never see it.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <unordered_map>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granum/engine/simulation.hpp"

namespace granum {

namespace engine_detail {

struct Scratch {
  std::vector<ContactInBlock> in;    // a chunk's touching contacts, in blocks (ContactBatch)
  std::vector<ContactOutBlock> out;
  std::vector<Real> hist;
  std::vector<Index> slot;
  std::vector<WallContactGeom> geom;  // wall geometry of a chunk's candidates, widened to whole spheres
};

inline int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// This thread's share [first, second) of n items in a parallel region: a fixed partition by thread number, so the
// thread that drifts a body also updates its spheres, sums its forces and kicks it (no barrier in between).
inline std::pair<std::size_t, std::size_t> thread_range(std::size_t n) {
  const std::size_t t = static_cast<std::size_t>(thread_id()), nt = static_cast<std::size_t>(team_size());
  return {n * t / nt, n * (t + 1) / nt};
}

// max that keeps a NaN (std::max drops it): a body gone non-finite must make the displacement NaN, so that the
// rebuild check finds a rebuild due and the health check names the body at once.
inline Real max_keep_nan(Real a, Real b) { return (b > a || std::isnan(b)) ? b : a; }

inline bool key_less(Index a0, Index a1, Index b0, Index b1) { return a0 < b0 || (a0 == b0 && a1 < b1); }

}  // namespace engine_detail

using namespace engine_detail;

struct Simulation::Impl {
  SimulationSetup s;
  ParticleState st;
  std::vector<const Wall*> wall_ptrs;
  std::vector<std::vector<Index>> wall_part_mat;
  mutable SimView view;
  Real dt = 0, t_rayleigh = std::numeric_limits<Real>::infinity(), skin = 0, cell = 0, r_max = 0;
  // How far beyond touching the contact model acts (ContactModel::reach, m; 0 for every law that needs touching
  // spheres): pairs and wall contacts with a gap below it go to the model too, with overlap = -gap.
  Real reach = 0;
  Real time = 0;
  long long step = 0;
  int threads = 1;
  int H = 0;
  int chunk = 2048;
  Index nm = 0;
  bool second_order = true;

  // per sphere
  std::vector<Vec3> x_build;
  std::vector<std::uint8_t> lone;  // the sphere is its body's only sphere, at the COM (sphere centre = body x)
  std::vector<int> ccount;
  // contact slots: [0, P) sphere pairs sorted by (i, j); [P, P + W) wall candidates, grouped by wall, each group
  // sorted by (sphere, feature)
  std::vector<Index> pi, pj;
  std::vector<WallCandidate> wc;
  std::vector<std::size_t> wall_begin;  // size walls + 1, offsets into wc
  std::vector<WallContactGeom> wg;
  // Contact outputs of the last force evaluation, stored for TOUCHING contacts only (a neighbour slot is touching
  // in about one case in four: 72 B per slot would be the largest memory item): chunk c's touching contacts in slot
  // order, and per slot its index there (valid when touch == 1).
  struct ContactForce {
    // user-provided and empty: the resize() of a chunk's outputs, which process_chunk writes in full, would
    // otherwise zero them first (value initialisation: a memset that took 2 % of a drum step)
    ContactForce() {}  // NOLINT(modernize-use-equals-default): "= default" would bring the zeroing back
    ContactForce(const Vec3& f_, const Vec3& ti_, const Vec3& tj_, Index i_, Index j_)
        : f(f_), ti(ti_), tj(tj_), i(i_), j(j_) {}
    Vec3 f, ti, tj;
    Index i, j;  // the spheres (j = -1 for a wall contact): what the reduction adds the force to
  };
  std::vector<std::vector<ContactForce>> chunk_out;
  std::vector<std::int32_t> oidx;
  int chunk_shift = 11;  // chunk = 1 << chunk_shift contacts
  const ContactForce& out_of(std::size_t slot) const {
    return chunk_out[slot >> chunk_shift][static_cast<std::size_t>(oidx[slot])];
  }
  std::vector<std::uint8_t> touch;  // 1 touching; 0 not touching and history zero; 2 not evaluated since the rebuild
  // Contact history (H values per contact), stored for the contacts that have one only: per chunk, compact and in
  // slot order. A touching slot (touch == 1) has its history at chunk_hist[chunk][oidx * H], parallel to its output;
  // after a rebuild (touch == 2) the history carried over is laid out the same way (oidx < 0: none, zero). A slot not
  // touching has none. The per-slot array this replaces was streamed through every step although ~9 slots in 10 do
  // not touch (drum_wheat: 18 % of the time in its copies), and was the largest memory item after the lists.
  std::vector<std::vector<Real>> chunk_hist;
  const Real* history_of(std::size_t slot) const {
    if (H == 0 || touch[slot] == 0 || oidx[slot] < 0) return nullptr;
    return chunk_hist[slot >> chunk_shift].data() + static_cast<std::size_t>(oidx[slot]) * static_cast<std::size_t>(H);
  }
  // The H history values of a slot into dst: its stored history, or zeros when it has none.
  void history_into(std::size_t slot, Real* dst) const {
    if (const Real* src = history_of(slot)) std::copy_n(src, H, dst);
    else std::fill_n(dst, H, 0.0);
  }
  // Contact chunks of this force pass (prepare_force_pass).
  std::size_t n_chunks = 0;
  // The step's work split (assign_chunks, at each force pass after a rebuild): thread t computes contact chunks
  // [chunk_begin[t], chunk_begin[t + 1]) and owns bodies [body_split[t], body_split[t + 1]) (drift, sphere update,
  // reduction, kick), the bodies whose pairs those chunks hold. The two cores of the development machine are
  // ~220 ns apart for a cache line (docs/performance.md): chunks handed out dynamically moved the contact
  // outputs, histories and sphere data between the cores every step; now each stays with its owner. Built for a
  // team of owner_team() threads; a team of another size takes dynamic chunks and equal body shares.
  std::vector<std::size_t> chunk_begin, body_split;
  int owner_team() const { return static_cast<int>(chunk_begin.size()) - 1; }  // -1 before the first split
  // Each thread's chunks of the pass as a two-ended queue: the owner takes them from the front, a thread done with
  // its own steals from the back (for thread t + 1 stealing from t, the end next to its own bodies). The two cores need
  // not be equally fast: on the development machine one ran a 1-thread benchmark 15-30 % slower than the other, so a
  // fixed split would leave the faster one waiting. Front and back share one word: one compare-and-swap per chunk.
  struct alignas(64) ChunkQueue {
    std::atomic<std::uint64_t> front_back{0};  // front | back << 32; empty when front == back
  };
  std::vector<ChunkQueue> chunk_queue;  // one per thread of the split (never resized in place: atomics do not move)
  // The chunks of the pass, each computed once: own chunks first, then stolen ones (called by every thread).
  void run_chunks(Scratch& sc, const StepContext& ctx);
  std::pair<std::size_t, std::size_t> body_range() const {  // this thread's bodies in a parallel region
    const std::size_t t = static_cast<std::size_t>(thread_id());
    if (owner_team() == team_size() && body_split.back() == st.bodies.size())
      return {body_split[t], body_split[t + 1]};
    return thread_range(st.bodies.size());
  }
  // The lowest and highest sphere index among chunk c's touching contacts (lo > hi: none): the reduction skips
  // the chunks that hold none of a thread's spheres (most of the other threads' chunks, once bodies are in
  // space order), instead of reading them across the cores.
  std::vector<Index> chunk_lo, chunk_hi;
  void assign_chunks(int team_threads);  // chunk_begin, body_split, empty queues for this pass (serial)
  // Moves body_split so that each thread's body work takes the same time (master, between the positions' and the
  // contacts' barriers of a step): body_seconds is each thread's last measured body work, body_cost its smoothed
  // seconds per body.
  void balance_bodies();
  std::vector<double> body_seconds, body_cost;
  // Per-thread partial results of a parallel region, combined in thread order after it.
  std::vector<Real> thread_m2;
  Real max_displacement() const {  // over thread_m2, keeping a NaN
    Real m = 0;
    for (Real v : thread_m2) m = max_keep_nan(m, v);
    return m;
  }
  std::vector<long long> thread_cpp, thread_cpw;
  // Shared decisions of a parallel region (written on the master thread, read by every thread after a barrier).
  bool rebuild_now = false;
  bool pending_disp = false, pending_disp_valid = false;  // thread_m2 holds this step's displacement, to combine
  std::exception_ptr region_error;  // an exception thrown in a `single` (cannot leave the region): rethrown after it
  // Linked-cell grid of the rebuild in progress (rebuild_bin -> rebuild_pairs).
  int grid_dims[3] = {1, 1, 1};
  std::size_t pair_blocks = 0, pair_block_size = 0;
  std::vector<Real> wall_travel;
  bool need_rebuild = true;
  bool forces_valid = false;
  long long n_rebuilds = 0, n_pp = 0, n_pw = 0;
  std::vector<Scratch> scratch;
  // linked cells
  std::vector<Index> cell_start, cell_items, sphere_cell;
  struct CellSphere {  // a sphere's data for the pair search, in cell order (cell_items)
    Real x, y, z, r;
    Index body_id, index;  // its body's id (BodyArrays::id), its index
  };
  std::vector<CellSphere> cell_sphere;
  std::vector<std::vector<std::pair<Index, Index>>> block_pairs;
  // insertion hash
  std::unordered_map<std::uint64_t, std::vector<Index>> ins_hash;
  long long ins_hash_step = -1;
  std::size_t ins_hash_n = 0;
  Real ins_cell = 1;
  std::mt19937_64 rng;
  // Where the run is, so that a restored checkpoint continues the same loop: 0 nothing inserted yet, 1 settling,
  // 2 inserted and settled, 3 in run(), 4 run() finished.
  int phase = 0;
  long long settle_k = 0;                // steps taken while settling
  Real settle_e = 0, settle_t_end = 0;   // settling target (J per body) and time limit
  long long run_start_step = 0, run_steps = 0;
  // instability checks
  Vec3 domain_lo = Vec3::Constant(-std::numeric_limits<Real>::infinity());
  Vec3 domain_hi = Vec3::Constant(std::numeric_limits<Real>::infinity());
  mutable Real ke_last = -1;                     // kinetic energy at the last check (< 0: none yet)
  mutable long long ke_last_step = 0;
  long long checkpoint_every = 0;        // steps, from setup.checkpoint_interval

  std::size_t P() const { return pi.size(); }
  // Threads for a loop of `work` items: small loops run serially (a team costs more than they do).
  int nt(std::size_t work) const { return work >= static_cast<std::size_t>(chunk) ? threads : 1; }
  std::size_t nslots() const { return pi.size() + wc.size(); }

  void prepare_shapes();
  void compute_time_step();
  // Sphere centres from the bodies. With measure = true it also records the largest squared displacement since the
  // last neighbour build (fused with the rebuild check of the next force pass: one pass over the spheres).
  void update_spheres(bool measure = false);
  // The same for bodies [k0, k1) (called by each thread of a region on its range); returns the largest squared
  // displacement when measuring, else 0.
  Real update_sphere_range(std::size_t k0, std::size_t k1, bool measure);
  bool can_measure() const { return !need_rebuild && x_build.size() == st.spheres.size(); }
  Real disp2 = 0;
  bool disp_valid = false;
  int team() const;  // threads of the step's parallel region
  // Around a force-pass region: clears the per-thread partials and the held exception; then rethrows it, or sums
  // the threads' contact counts.
  void begin_region();
  void end_region();
  // n time steps (integration, sphere update, rebuild check, forces, reduction, integration) in ONE parallel
  // region, the clock advanced; nothing serial runs between them (quiet_steps says how many may).
  void advance(long long n_steps);
  // How many of the next n steps (>= 1) may run in one advance(): no inserter active before one of them but the
  // first, no health check due after one of them but the last.
  long long quiet_steps(long long n) const;
  // Steps until the step count is a multiple of `every` (at least 1; "never" for every <= 0): where a schedule of
  // observers, health checks or checkpoints falls due next.
  long long steps_to_multiple(long long every) const {
    return every > 0 ? every - step % every : std::numeric_limits<long long>::max();
  }
  // Steps until maybe_checkpoint() saves next.
  long long steps_to_checkpoint() const {
    return s.checkpoint ? steps_to_multiple(checkpoint_every) : std::numeric_limits<long long>::max();
  }
  // n steps as Simulation::step() defines one: inserters, the first force pass if needed, advance(n), wall poses,
  // health check.
  void take_steps(Simulation& self, long long n);
  // The force pass on its own (before the first second-order step; after a restore), in its own region.
  void compute_forces(Real t_force);
  // Called by every thread of a region: rebuild check (and rebuild), wall geometry, contacts, elastic energy. On an
  // exception in the serial part, region_error is set and every thread returns.
  void forces_in_region(const StepContext& ctx);
  void prepare_force_pass();             // chunk count of this pass (serial)
  // Exact wall geometry of wall candidates [w0, w1) into wg (called per contact chunk, from process_chunk).
  void evaluate_walls(std::size_t w0, std::size_t w1, Scratch& sc);
  // Body force and torque from the contact outputs for bodies [b0, b1) (fixed summation order); counts contacts.
  void reduce_bodies(std::size_t b0, std::size_t b1, long long& pp, long long& pw);
  bool check_rebuild();                  // the rebuild decision, recorded (rebuild_due + record_check)
  bool rebuild_due(Real m2) const;       // the decision for a largest squared displacement m2; changes nothing
  void record_check();                   // the check's state changes when no rebuild follows (wall travel)
  bool force_pass_ready = false;         // n_chunks and the chunk arrays match the lists (prepare_force_pass)
  void rebuild();                        // rebuild_bin + rebuild_pairs (own region) + rebuild_merge
  void rebuild_bin();                    // serial: grid, sphere cells
  void rebuild_pairs();                  // every thread of a region (or serially outside one): pair search
  void rebuild_merge();                  // serial: pair list, wall candidates, history carried over
  // serial, in rebuild_bin when due (SimulationSetup::reorder_every): bodies and spheres renumbered in cell order,
  // the slots' sphere indices with them; sets renumbered (the old slots are then no longer in key order)
  void reorder_bodies();
  bool renumbered = false;
  long long n_reorders = 0;
  void define_domain();                  // bounding box of the walls and the bed for the domain check
  void maybe_check(bool force) const;    // the health check when due (or forced), throws SimulationError
  void maybe_checkpoint(const Simulation& self) const;
  // duration = "auto": some observer is done and none needs more steps
  bool observers_done() const;
  // The engine section, bodies and spheres of a saved state (load_state, parse_bed).
  void read_bodies_part(ByteReader& r, Real& saved_dt, std::uint64_t& saved_shapes, std::int32_t& saved_history);
  void process_chunk(std::size_t chunk_id, Scratch& sc, const StepContext& ctx, Real& energy);
  bool overwrite_outputs = false;  // the contact model sets its outputs (ContactBatch::overwrite): not cleared
  std::vector<Real> chunk_energy;        // elastic energy per contact chunk of the last force evaluation
  Real elastic_energy = 0;
  void fill_view() const;
  std::vector<ContactRecord> contact_records() const;
  std::uint64_t hash_key(const Vec3& x) const {
    const auto q = [&](Real v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / ins_cell)) + (1 << 20)) & 0x1FFFFF; };
    return (q(x.x()) << 42) | (q(x.y()) << 21) | q(x.z());
  }
  void refresh_ins_hash();
};

}  // namespace granum
