// Kernel micro-benchmarks (Google Benchmark): the fused Hertz-Mindlin + CDT contact kernel of the hertz_mindlin
// plugin (contacts/s; GRANUM_ISA=baseline times the baseline build where the CPU would take the AVX2 one), the
// neighbour rebuild (linked cells + Verlet pairs + wall candidates + history merge + CSR) on a 10 000-sphere drum
// lattice, the analytic drum wall (candidate search, exact geometry) and the Euler step of 9000 wheat clumps
// (translation + midpoint rotation: the integrator's share of a drum_wheat step).
#include <benchmark/benchmark.h>

#include <random>

#include "bench_common.hpp"

using namespace granum;
using namespace granum::bench;

namespace {

std::vector<ContactIn> random_contacts(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<ContactIn> in(n);
  for (auto& c : in) {
    c.n = Vec3(u(rng), u(rng), u(rng)).normalized();
    c.overlap = 1e-5 * (1.5 + u(rng));
    c.v_rel = Vec3(u(rng), u(rng), u(rng)) * 0.05;
    c.omega_i = Vec3(u(rng), u(rng), u(rng));
    c.omega_j = Vec3(u(rng), u(rng), u(rng));
    c.r_i = c.r_j = 1.75e-3;
    c.r_eff = 0.875e-3;
    c.m_eff = 0.5 * 1370 * 4.0 / 3.0 * kPi * 1.75e-3 * 1.75e-3 * 1.75e-3;
    c.arm_i = c.arm_j = 1.75e-3;
    c.pair = 0;
    c.wall = false;
  }
  return in;
}

void BM_ContactKernel(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  DrumSpec d;
  SimulationSetup s = drum_setup(d, {});
  Owned<ContactModel> model = hertz_mindlin_cdt();  // the plugin's build for this CPU, as in a scenario
  model->prepare(s.materials, s.interactions);
  const auto in = to_blocks(random_contacts(n, 1));
  std::vector<ContactOutBlock> out(in.size());
  std::vector<Real> hist(n * 3, 0.0);
  const StepContext ctx{5e-6, 0, 0};
  for (auto _ : state) {
    std::fill(out.begin(), out.end(), ContactOutBlock{});
    ContactBatch b;
    b.in = in;
    b.out = out;
    b.count = n;
    b.history = hist.data();
    b.history_stride = 3;
    model->compute(b, ctx);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["contacts/s"] = benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ContactKernel)->Arg(2048)->Arg(65536);

ShapeLibraryEntry sphere(Real r) {
  ShapeLibraryEntry e;
  e.generator = "spheres";
  e.material = 0;
  e.shape.offsets = {Vec3::Zero()};
  e.shape.radii = {r};
  return e;
}

void BM_NeighbourRebuild(benchmark::State& state) {
  DrumSpec d;
  d.threads = static_cast<int>(state.range(0));
  Simulation sim(drum_setup(d, {sphere(1.75e-3)}));
  for (const Vec3& p : drum_lattice(d, 10000, 3.52e-3, 1.9e-3, 3)) sim.add_body(0, p, Quat::Identity(), Vec3::Zero());
  sim.step();
  for (auto _ : state) sim.rebuild_neighbours();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 10000);
  state.counters["pairs"] = static_cast<double>(sim.n_neighbour_pairs());
  state.counters["spheres/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 10000, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NeighbourRebuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_DrumWall(benchmark::State& state) {
  DrumSpec d;
  SphereArrays sp;
  for (const Vec3& p : drum_lattice(d, 10000, 3.52e-3, 1.9e-3, 3)) {
    sp.x.push_back(p);
    sp.offset.push_back(Vec3::Zero());
    sp.radius.push_back(1.75e-3);
    sp.body.push_back(static_cast<Index>(sp.body.size()));
    sp.material.push_back(0);
  }
  MaterialTable materials;
  Material glass;
  glass.name = "glass";
  materials.add(glass);
  const Owned<Wall> drum = drum_wall(0.15, 0.05, Vec3(0, -0.025, 0), 5, materials, "glass");
  Wall& w = *drum;
  w.set_time(1);
  std::vector<WallCandidate> cand;
  w.find_candidates(sp, 0.7e-3, cand);
  std::vector<WallContactGeom> g(cand.size());
  const bool eval_only = state.range(0) == 1;
  for (auto _ : state) {
    if (!eval_only) {
      cand.clear();
      w.find_candidates(sp, 0.7e-3, cand);
    }
    w.evaluate(sp, cand, g);
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["candidates"] = static_cast<double>(cand.size());
  state.counters["wall contacts/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * cand.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DrumWall)->Arg(0)->Arg(1);

}  // namespace

// 9000 seven-sphere wheat clumps (principal moments of the benchmark seed, the axial one about x: I_y = I_z)
// at random orientations, spinning at ~10 rad/s with small forces and torques; arg 0: I_y, I_z two ulps apart (as
// a voxel integration may give them), arg 1: exactly axisymmetric, arg 2: isotropic (the spheres' one-quaternion
// path, for scale).
void BM_ClumpEuler(benchmark::State& state) {
  const std::size_t n = 9000;
  const Real dt = 6.5e-6, m = 4.6e-5;
  Vec3 inertia(2.1e-11, 1.31e-10, 1.31e-10);
  if (state.range(0) == 0) inertia.z() = std::nextafter(std::nextafter(inertia.z(), 1.0), 1.0);
  if (state.range(0) == 2) inertia = Vec3::Constant(inertia.y());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> u(-1, 1);
  BodyArrays b;
  for (std::size_t k = 0; k < n; ++k) {
    b.x.emplace_back(0.05 * u(rng), 0.02 * u(rng), 0.05 * u(rng));
    b.v.emplace_back(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
    b.q.push_back(Quat(u(rng), u(rng), u(rng), u(rng)).normalized());
    b.mass.push_back(m);
    b.inertia.push_back(inertia);
    b.L.push_back(inertia.cwiseProduct(Vec3(u(rng), u(rng), u(rng)) * 10.0));
    b.omega.push_back(Vec3::Zero());
    b.force.push_back(m * Vec3(u(rng), u(rng), u(rng)));
    b.torque.push_back(1e-9 * Vec3(u(rng), u(rng), u(rng)));
  }
  const Owned<Integrator> euler = from_plugin<Integrator>(Kind::integrator, "euler", toml::table{});
  for (auto _ : state) {
    euler->post_force(b, dt, 0, n);
    benchmark::DoNotOptimize(b.q.data());
  }
  state.counters["bodies/s"] = benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClumpEuler)->Arg(0)->Arg(1)->Arg(2);

BENCHMARK_MAIN();
