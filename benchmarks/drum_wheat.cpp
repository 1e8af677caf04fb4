// Fill: seeds on a lattice aligned with the axis (about 1.6 times as loose as a settled bed). Settling, untimed:
// `--settle-steps` steps with the grains and walls `--soften` times softer (shear modulus; the Rayleigh step grows
// by its square root) while the drum turns, so the lattice collapses into a dense, disordered bed in a fraction of
// the cost, then half as many steps at the square root of that softening; the settled state goes (at rest) into a
// simulation at the real stiffness per thread count, which relaxes `--relax-steps` steps (the bed's overlaps
// shrink to the stiff ones) before `--steps` timed steps. After each stiffening the bodies are stopped every 250
// steps (quenching): the elastic energy the stiffer copy releases would otherwise throw the bed apart.
// Reports simulated seconds per wall-clock hour and sphere-steps/s; one JSON line per thread count.
//   drum_wheat [--seeds 9000] [--threads 1,2] [--steps 1000] [--settle-steps 6000] [--soften 100] [--relax-steps 2000]
//              [--skin 0.46e-3[,...]]   (each skin is timed with each thread count)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include <fmt/format.h>

#include "bench_common.hpp"

using namespace granum;
using namespace granum::bench;

namespace {

ShapeLibraryEntry wheat_seed() {
  ShapeLibraryEntry seed;
  seed.generator = "wheat";
  seed.label = "wheat7";
  seed.material = 0;
  const Real mm = 1e-3;
  const Real xs[7] = {-2.6, -1.8, -0.9, 0, 0.9, 1.8, 2.6}, rs[7] = {0.575, 1.1, 1.5, 1.6, 1.5, 1.1, 0.575};
  for (int k = 0; k < 7; ++k) {
    seed.shape.offsets.push_back(Vec3(xs[k] * mm, 0, 0));
    seed.shape.radii.push_back(rs[k] * mm);
  }
  return seed;
}

constexpr Real kSettleSkin = 0.46e-3;  // m: 0.4 smallest sphere diameter

SimulationSetup wheat_setup(const DrumSpec& d, Real skin) {
  SimulationSetup s = drum_setup(d, {wheat_seed()});
  s.dt = 0;
  s.dt_rayleigh_fraction = 0.30;
  s.skin = skin;
  s.integrator = own<Integrator>(std::make_unique<EulerIntegrator>());
  return s;
}

// Seeds along the drum axis (y), pitch 6.7 mm along y and 3.35 mm across, lowest first.
std::vector<Vec3> wheat_lattice(const DrumSpec& d, std::size_t n) {
  const Real mm = 1e-3, px = 3.35 * mm, py = 6.7 * mm, Rin = 0.5 * d.diameter - 1.7 * mm;
  std::vector<Vec3> pts;
  const int ny = static_cast<int>((d.length - py) / py) + 1;
  for (int iz = -30; iz <= 30; ++iz)
    for (int ix = -30; ix <= 30; ++ix) {
      const Real x = ix * px, z = iz * px;
      if (x * x + z * z > Rin * Rin) continue;
      for (int iy = 0; iy < ny; ++iy) pts.emplace_back(x, -0.5 * d.length + 0.5 * py + 0.05 * mm + iy * py, z);
    }
  std::stable_sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); });
  if (pts.size() > n) pts.resize(n);
  return pts;
}

// Touching contacts per sphere (a sphere-sphere contact counts for both spheres).
double contacts_per_sphere(const Simulation& sim) {
  return (2.0 * static_cast<double>(sim.n_contacts()) + static_cast<double>(sim.n_wall_contacts())) /
         static_cast<double>(sim.state().spheres.size());
}

double mean_speed(const Simulation& sim) {
  const auto& v = sim.state().bodies.v;
  double s = 0;
  for (const Vec3& x : v) s += x.norm();
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The snapshot's seeds, at rest, into a fresh simulation (the next, stiffer settling stage or a timed run).
void add_at_rest(Simulation& sim, const Snapshot& snap) {
  for (std::size_t k = 0; k < snap.x.size(); ++k) sim.add_body(0, snap.x[k], snap.q[k], Vec3::Zero());
}

// Steps with every body stopped each 250 steps (quenching): takes out the elastic energy that a stiffer copy of a
// softer bed releases, which e = 0.4 alone would damp only over many bounces.
void quenched_steps(Simulation& sim, long n) {
  for (long done = 0; done < n;) {
    const long k = std::min<long>(250, n - done);
    sim.steps(k);
    done += k;
    for (std::size_t b = 0; b < sim.state().bodies.size(); ++b)
      sim.set_body_velocity(static_cast<Index>(b), Vec3::Zero(), Vec3::Zero());
  }
}

}  // namespace

int main(int argc, char** argv) {
  check_args(argc, argv, {"--seeds", "--threads", "--steps", "--settle-steps", "--soften", "--relax-steps", "--skin", "--order", "--reorder-every"},
             "drum_wheat [--seeds 9000] [--threads 1,2] [--steps 1000] [--settle-steps 6000] [--soften 100] "
             "[--relax-steps 2000] [--skin 0.46e-3[,...]] [--order lattice|shuffled] [--reorder-every 20]");
  pin_malloc_mmap_threshold();  // as the granum program does: the peak RSS stays flat over rebuilds
  const long seeds = std::stol(arg_value(argc, argv, "--seeds", "9000"));
  const long steps = std::stol(arg_value(argc, argv, "--steps", "1000"));
  const long settle = std::stol(arg_value(argc, argv, "--settle-steps", "6000"));
  const Real soften = std::stod(arg_value(argc, argv, "--soften", "100"));
  const long relax = std::stol(arg_value(argc, argv, "--relax-steps", "2000"));
  // Verlet skins of the timed runs, m (0.46 mm = 0.4 smallest sphere diameter; settling keeps that one)
  const std::vector<double> skins = number_list<double>(arg_value(argc, argv, "--skin", "0.46e-3"));
  const std::vector<long> threads = number_list<long>(arg_value(argc, argv, "--threads", "1,2"));
  const std::string order = arg_value(argc, argv, "--order", "lattice");
  const int reorder_every = std::stoi(arg_value(argc, argv, "--reorder-every", "20"));
  if (order != "lattice" && order != "shuffled") {
    std::fprintf(stderr, "drum_wheat: --order is lattice or shuffled, not %s\n", order.c_str());
    return 2;
  }
  const Quat along_y(Eigen::AngleAxis<Real>(0.5 * kPi, Vec3::UnitZ()));  // body x -> world y
  // Settling in stages of decreasing softness (soften, then its square root): each stage starts at rest from the
  // last one's positions. Going from 100x softer to the real stiffness at once would fire the bed apart (measured:
  // mean speed 0.97 m/s after 500 steps): the stored elastic energy scales with the stiffness ratio to the 5/3.
  Snapshot snap;
  const int nthreads = static_cast<int>(*std::max_element(threads.begin(), threads.end()));
  for (int stage = 0; stage < 2; ++stage) {
    const Real factor = stage == 0 ? soften : std::sqrt(soften);
    const long n_steps = stage == 0 ? settle : settle / 2;
    DrumSpec ds;
    ds.reorder_every = reorder_every;
    ds.shear_modulus /= factor;
    ds.threads = nthreads;
    Simulation sim(wheat_setup(ds, kSettleSkin));
    if (stage == 0) {
      std::vector<Vec3> at = wheat_lattice(ds, static_cast<std::size_t>(seeds));
      // "shuffled": the seeds in random order, as an inserter that drops them at random places makes it; the
      // lattice order keeps neighbours close in memory
      if (order == "shuffled") std::shuffle(at.begin(), at.end(), std::mt19937_64(12345));
      for (const Vec3& p : at) sim.add_body(0, p, along_y, Vec3::Zero());
    }
    else
      add_at_rest(sim, snap);
    const auto t0 = std::chrono::steady_clock::now();
    if (stage == 0) sim.steps(n_steps);
    else quenched_steps(sim, n_steps);
    const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // (after a quenched stage the bodies were just stopped: their mean speed says nothing)
    std::fprintf(stderr, "[settle] %zu seeds, %ld steps at dt %.3g s (shear modulus / %.3g) = %.3g s simulated in "
                 "%.1f s: %.2f contacts/sphere%s\n",
                 sim.state().bodies.size(), n_steps, sim.dt(), factor, sim.time(), ts, contacts_per_sphere(sim),
                 stage == 0 ? fmt::format(", mean speed {:.3g} m/s", mean_speed(sim)).c_str() : ", quenched");
    snap = snapshot(sim);
  }
  for (const Real skin : skins) {
    for (long th : threads) {
      reset_peak_rss();
      DrumSpec d;
      d.threads = static_cast<int>(th);
      d.reorder_every = reorder_every;
      Simulation sim(wheat_setup(d, skin));
      add_at_rest(sim, snap);
      quenched_steps(sim, relax);
      std::fprintf(stderr, "[relax] %ld quenched steps at the real stiffness: %.2f contacts/sphere\n", relax,
                   contacts_per_sphere(sim));
      const long long rebuilds_before = sim.n_rebuilds();
      const auto t0 = std::chrono::steady_clock::now();
      sim.steps(steps);
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t ns = sim.state().spheres.size(), nb = sim.state().bodies.size();
      const long long rebuilds = sim.n_rebuilds() - rebuilds_before;
      const double pairs = static_cast<double>(sim.n_neighbour_pairs()) / static_cast<double>(ns);
      const double sim_s = static_cast<double>(steps) * sim.dt();
      const double per_hour = sim_s / el * 3600.0;
      const double rate = static_cast<double>(ns) * static_cast<double>(steps) / el;
      const double cps = contacts_per_sphere(sim);
      const double bps = 1024.0 * static_cast<double>(peak_rss_kib()) / static_cast<double>(ns);
      const double ccd_hours = 13.0 * 5.0 / per_hour;  // the paper's CCD: 13 runs of 5 s simulated
      std::printf("drum_wheat seeds=%zu spheres=%zu threads=%ld dt=%.3g s steps=%ld: %.2f s, %.3e sphere-steps/s, "
                  "%.1f simulated s per wall-clock hour (13-run CCD of 5 s: %.1f h), %.2f contacts/sphere, "
                  "peak RSS %.0f B/sphere, skin %.3g mm: %.2f neighbour pairs/sphere, %lld rebuilds\n",
                  nb, ns, th, sim.dt(), steps, el, rate, per_hour, ccd_hours, cps, bps, skin * 1e3, pairs, rebuilds);
      std::printf("JSON {\"bench\":\"drum_wheat\",\"seeds\":%zu,\"spheres\":%zu,\"threads\":%ld,\"dt\":%.4g,"
                  "\"steps\":%ld,\"seconds\":%.4f,\"sphere_steps_per_s\":%.5e,\"simulated_s_per_hour\":%.3f,"
                  "\"ccd_hours\":%.2f,\"contacts_per_sphere\":%.3f,\"peak_rss_bytes_per_sphere\":%.1f,\"skin_m\":%.4g,"
                  "\"pairs_per_sphere\":%.3f,\"rebuilds\":%lld,%s}\n",
                  nb, ns, th, sim.dt(), steps, el, rate, per_hour, ccd_hours, cps, bps, skin, pairs, rebuilds,
                  builds_json().c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
