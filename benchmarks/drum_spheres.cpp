// drum_spheres: the sphere-drum throughput benchmark (the workload of the LIGGGHTS decks of liggghts_side_by_side.sh).
// Monodisperse spheres d = 3.5 mm in the 150 mm drum at 5 rpm (50 mm long for 10 000 spheres, lengthened axially to
// 300 mm for 60 000), fixed dt = 5e-6 s. Fill: jittered lattice, then settle UNTIMED at dt_settle (default 2e-5 s,
// as in.drum_prep) with the drum turning; the settled state (x, q, v, omega) is copied into a fresh simulation per
// thread count, which then runs `--warm` untimed steps (contact history builds up) and `--steps` timed steps.
// Prints sphere-steps/s, contacts per sphere (sphere-sphere + wall, touching, per sphere) and peak RSS per sphere,
// plus one JSON line per configuration (prefix "JSON ").
// `--init DUMP` starts from a LIGGGHTS dump of the bed instead of settling (one size: the dump's; x, v, omega of
// every sphere), so both codes time the same state (benchmarks/liggghts_side_by_side.sh).
//   drum_spheres [--sizes 10000,60000] [--threads 1,2] [--steps 20000] [--settle-steps 5000] [--warm 200] [--chunk 2048]
//                [--init DUMP]
#include <chrono>
#include <cstdio>

#include "bench_common.hpp"
#include "liggghts_dump.hpp"

using namespace granum;
using namespace granum::bench;

namespace {

ShapeLibraryEntry sphere(Real r) {
  ShapeLibraryEntry e;
  e.generator = "spheres";
  e.label = "sphere";
  e.material = 0;
  e.shape.offsets = {Vec3::Zero()};
  e.shape.radii = {r};
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  check_args(argc, argv,
             {"--sizes", "--threads", "--steps", "--settle-steps", "--warm", "--dt-settle", "--chunk", "--init"},
             "drum_spheres [--sizes 10000,60000] [--threads 1,2] [--steps 20000] [--settle-steps 5000] [--warm 200] "
             "[--dt-settle 2e-5] [--chunk 2048] [--init LIGGGHTS_DUMP]");
  pin_malloc_mmap_threshold();  // as the granum program does: the peak RSS stays flat over rebuilds
  const std::string init = arg_value(argc, argv, "--init", "");
  Snapshot given;
  if (!init.empty()) {
    try {
      given = read_liggghts_dump(init);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drum_spheres: %s\n", e.what());
      return 2;
    }
  }
  const auto sizes = init.empty() ? number_list<long>(arg_value(argc, argv, "--sizes", "10000,60000"))
                                  : std::vector<long>{static_cast<long>(given.x.size())};
  const auto threads = number_list<long>(arg_value(argc, argv, "--threads", "1,2"));
  const long steps = std::stol(arg_value(argc, argv, "--steps", "20000"));
  const long settle = std::stol(arg_value(argc, argv, "--settle-steps", "5000"));
  const long warm = std::stol(arg_value(argc, argv, "--warm", "200"));
  const Real dt_settle = std::stod(arg_value(argc, argv, "--dt-settle", "2e-5"));
  const int chunk = std::stoi(arg_value(argc, argv, "--chunk", "2048"));  // contact slots per batch
  const Real r = 1.75e-3;
  const long rss_empty = current_rss_kib();  // the process before any simulation (libraries, runtime)
  for (long n : sizes) {
    DrumSpec d;
    d.contact_chunk = chunk;
    d.length = n > 20000 ? 0.050 * static_cast<Real>(n) / 10000.0 : 0.050;
    // settle once (1 thread: deterministic, and on a shared machine the cheapest), untimed
    Snapshot snap = given;
    if (init.empty()) {
      DrumSpec ds = d;
      ds.dt = dt_settle;
      ds.threads = 1;
      Simulation sim(drum_setup(ds, {sphere(r)}));
      for (const Vec3& p : drum_lattice(d, static_cast<std::size_t>(n), 2.0 * r * 1.04, r * 1.1, 7))
        sim.add_body(0, p, Quat::Identity(), Vec3::Zero());
      const auto t0 = std::chrono::steady_clock::now();
      sim.steps(settle);
      const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "[settle] %ld spheres, %ld steps at dt %.3g s in %.1f s\n", n, settle, dt_settle, ts);
      snap = snapshot(sim);
    }
    for (long th : threads) {
      // this simulation's own peak: the settling run and earlier thread counts are gone, their pages returned
      const bool peak_reset = reset_peak_rss();
      DrumSpec dr = d;
      dr.threads = static_cast<int>(th);
      Simulation sim(drum_setup(dr, {sphere(r)}));
      for (std::size_t k = 0; k < snap.x.size(); ++k) {
        sim.add_body(0, snap.x[k], snap.q[k], snap.v[k]);
        sim.set_body_velocity(static_cast<Index>(k), snap.v[k], snap.w[k]);
      }
      sim.steps(warm);
      const long long reb0 = sim.n_rebuilds();
      double contacts = 0;
      long samples = 0;
      const auto t0 = std::chrono::steady_clock::now();
      const long sample_every = std::max<long>(1, steps / 20);
      // in runs of sample_every steps: steps() takes each in one parallel region, as granum run does between its
      // observers (one step per call would time a region per step)
      for (long k = 0; k < steps; k += sample_every) {
        sim.steps(std::min(sample_every, steps - k));
        contacts += static_cast<double>(sim.n_contacts() + sim.n_wall_contacts());
        ++samples;
      }
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t ns = sim.state().spheres.size();
      const double rate = static_cast<double>(ns) * static_cast<double>(steps) / el;
      // contacts per sphere as LIGGGHTS' contact/atom: each sphere-sphere contact counts for both spheres
      const double cps = (2.0 * static_cast<double>(sim.n_contacts()) + static_cast<double>(sim.n_wall_contacts())) /
                         static_cast<double>(ns);
      const double mean_contacts = contacts / static_cast<double>(std::max(1L, samples));
      const long hwm = peak_rss_kib();
      const double bytes_per_sphere = 1024.0 * static_cast<double>(hwm) / static_cast<double>(ns);
      // peak RSS above the empty process (with peak_reset false, the settling simulation counts in the peak too)
      const double incr_per_sphere = 1024.0 * static_cast<double>(hwm - rss_empty) / static_cast<double>(ns);
      const unsigned long long hash = state_hash(sim.state());
      std::printf("drum_spheres n=%zu length=%.3f m threads=%ld steps=%ld: %.3f s, %.3e sphere-steps/s, "
                  "%.2f contacts/sphere (%.0f touching contacts mean), %lld rebuilds, peak RSS %.0f B/sphere "
                  "(%.0f B/sphere above the empty process%s), state hash %016llx\n",
                  ns, d.length, th, steps, el, rate, cps, mean_contacts, sim.n_rebuilds() - reb0, bytes_per_sphere,
                  incr_per_sphere, peak_reset ? "" : "; peak not reset: includes the settling run", hash);
      {  // the engine's arrays by item (vector capacities), bytes per sphere
        std::size_t total = 0;
        std::printf("  engine arrays per sphere:");
        for (const auto& [item, bytes] : sim.memory_bytes()) {
          total += bytes;
          std::printf(" %s %.0f", item.c_str(), static_cast<double>(bytes) / static_cast<double>(ns));
        }
        std::printf(" | total %.0f B (neighbour slots per sphere %.2f)\n", static_cast<double>(total) / static_cast<double>(ns),
                    static_cast<double>(sim.n_neighbour_pairs()) / static_cast<double>(ns));
      }
      std::printf("JSON {\"bench\":\"drum_spheres\",\"spheres\":%zu,\"drum_length_m\":%.3f,\"threads\":%ld,"
                  "\"steps\":%ld,\"dt\":%.3g,\"seconds\":%.4f,\"sphere_steps_per_s\":%.5e,\"contacts_per_sphere\":%.3f,"
                  "\"rebuilds\":%lld,\"peak_rss_bytes_per_sphere\":%.1f,\"rss_increment_bytes_per_sphere\":%.1f,"
                  "\"state_hash\":\"%016llx\",%s}\n",
                  ns, d.length, th, steps, d.dt, el, rate, cps, sim.n_rebuilds() - reb0, bytes_per_sphere,
                  incr_per_sphere, hash, builds_json().c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
