// drum_wheat: the paper's drum (150 mm x 50 mm, 5 rpm) with 9000 seven-sphere wheat-like seeds (63 000 spheres),
// dt = 30 % of the Rayleigh time of the smallest sphere, Euler integration, wheat material (G = 1.13e7, nu = 0.22,
// rho = 1370, e = 0.4, mu_s = 0.3, mu_r = 0.3 CDT on all pairs). The seed is a stand-in for the wheat plugin's shape:
// 7 spheres on a line, radii 0.575..1.6 mm, 6.3 mm long (smallest sphere r = 0.575 mm as the paper's seed tip).
// Fill: seeds on a lattice aligned with the axis, settle `--settle-steps` untimed, then time `--steps` steps.
// Reports simulated seconds per wall-clock hour and sphere-steps/s; one JSON line per thread count.
//   drum_wheat [--seeds 9000] [--threads 1,2] [--steps 1000] [--settle-steps 3000]
#include <chrono>
#include <cstdio>
#include <sstream>

#include "bench_common.hpp"

using namespace granum;
using namespace granum::bench;

int main(int argc, char** argv) {
  const long seeds = std::stol(arg_value(argc, argv, "--seeds", "9000"));
  const long steps = std::stol(arg_value(argc, argv, "--steps", "1000"));
  const long settle = std::stol(arg_value(argc, argv, "--settle-steps", "3000"));
  std::vector<long> threads;
  {
    std::stringstream ss(arg_value(argc, argv, "--threads", "1,2"));
    std::string t;
    while (std::getline(ss, t, ',')) threads.push_back(std::stol(t));
  }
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
  for (long th : threads) {
    DrumSpec d;
    d.threads = static_cast<int>(th);
    SimulationSetup s = drum_setup(d, {seed});
    s.dt = 0;
    s.dt_rayleigh_fraction = 0.30;
    s.skin = 0.4 * 0.575e-3 * 2;  // 0.46 mm
    s.integrator = own<Integrator>(std::make_unique<EulerIntegrator>());
    Simulation sim(std::move(s));
    // lattice: seeds along the drum axis (y), pitch 6.7 mm along y and 3.35 mm across
    const Real px = 3.35 * mm, py = 6.7 * mm, Rin = 0.075 - 1.7 * mm;
    std::vector<Vec3> pts;
    const int ny = static_cast<int>((d.length - py) / py) + 1;
    for (int iz = -30; iz <= 30; ++iz)
      for (int ix = -30; ix <= 30; ++ix) {
        const Real x = ix * px, z = iz * px;
        if (x * x + z * z > Rin * Rin) continue;
        for (int iy = 0; iy < ny; ++iy) pts.emplace_back(x, -0.5 * d.length + 0.5 * py + 0.05 * mm + iy * py, z);
      }
    std::stable_sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); });
    if (pts.size() > static_cast<std::size_t>(seeds)) pts.resize(static_cast<std::size_t>(seeds));
    const Quat along_y(Eigen::AngleAxis<Real>(0.5 * kPi, Vec3::UnitZ()));  // body x -> world y
    for (const Vec3& p : pts) sim.add_body(0, p, along_y, Vec3::Zero());
    sim.steps(settle);
    const auto t0 = std::chrono::steady_clock::now();
    sim.steps(steps);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t ns = sim.state().spheres.size(), nb = sim.state().bodies.size();
    const double sim_s = static_cast<double>(steps) * sim.dt();
    const double per_hour = sim_s / el * 3600.0;
    const double rate = static_cast<double>(ns) * static_cast<double>(steps) / el;
    const double cps = (2.0 * static_cast<double>(sim.n_contacts()) + static_cast<double>(sim.n_wall_contacts())) /
                       static_cast<double>(ns);
    const double bps = 1024.0 * static_cast<double>(peak_rss_kib()) / static_cast<double>(ns);
    std::printf("drum_wheat seeds=%zu spheres=%zu threads=%ld dt=%.3g s steps=%ld: %.2f s, %.3e sphere-steps/s, "
                "%.1f simulated s per wall-clock hour, %.2f contacts/sphere, peak RSS %.0f B/sphere\n",
                nb, ns, th, sim.dt(), steps, el, rate, per_hour, cps, bps);
    std::printf("JSON {\"bench\":\"drum_wheat\",\"seeds\":%zu,\"spheres\":%zu,\"threads\":%ld,\"dt\":%.4g,"
                "\"steps\":%ld,\"seconds\":%.4f,\"sphere_steps_per_s\":%.5e,\"simulated_s_per_hour\":%.3f,"
                "\"contacts_per_sphere\":%.3f,\"peak_rss_bytes_per_sphere\":%.1f}\n",
                nb, ns, th, sim.dt(), steps, el, rate, per_hour, cps, bps);
    std::fflush(stdout);
  }
  return 0;
}
