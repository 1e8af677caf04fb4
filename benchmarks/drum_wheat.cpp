// The real workload: the paper's drum as `granum run` makes it. The bed is the one `granum run SCENARIO` pours
// (default examples/wheat_drum/base.toml: 9000 seven-sphere seeds, G = 1.13e7 Pa, dt = 6.5 us, the drum turning at
// 5 rpm), saved once with `[start] save_bed` and cached under the build folder (making it is a full pour: about an
// hour on two cores). Each thread count then warm-starts a simulation from that bed with the scenario's own
// interactions and observers, exactly as `granum run --bed` does, and times `--steps` steps of run() after
// `--warmup` untimed ones.
//
// One JSON line per thread count: sphere-steps/s, touching contacts and candidate pairs per sphere, neighbour
// rebuilds, the engine's array bytes and the peak RSS per sphere, and the predicted wall time of the scenario's own
// protocol: cold (pour + settle + duration) and warm (the default warm settling + the fourth AOR sample).
//   drum_wheat [--scenario FILE] [--bed FILE] [--threads 1,2] [--steps 3000] [--warmup 300] [--set key=value]...
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "bench_common.hpp"
#include "granum/scenario/builder.hpp"
#include "granum/scenario/runtime.hpp"
#include "granum/scenario/scenario.hpp"
#include "granum/scenario/warm_start.hpp"

using namespace granum;
using namespace granum::bench;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<Runtime> runtime() {
  auto rt = std::make_unique<Runtime>(std::vector<fs::path>{GRANUM_BUILD_PLUGIN_DIR});
  rt->share_dir = GRANUM_SOURCE_SHARE_DIR;
  return rt;
}

// The bed `granum run` makes of the scenario, cached: BUILD/benchmarks/beds/<stem>/bed.gck.
fs::path cached_bed(const fs::path& scenario) {
  const fs::path dir = fs::path(GRANUM_BINARY_DIR) / "benchmarks" / "beds" / scenario.stem();
  const fs::path bed = dir / "bed.gck";
  if (fs::exists(bed)) return bed;
  std::fprintf(stderr, "drum_wheat: no cached bed; pouring one with granum run into %s (a full pour of the paper's "
               "drum takes about an hour on two cores) ...\n", dir.c_str());
  const std::string cmd = fmt::format("\"{}\" run \"{}\" --set start.save_bed=true --set simulation.duration=0.01 "
                                      "--output \"{}\" --force", GRANUM_EXE, scenario.string(), dir.string());
  if (std::system(cmd.c_str()) != 0 || !fs::exists(bed)) {
    std::fprintf(stderr, "drum_wheat: making the bed failed (%s)\n", cmd.c_str());
    std::exit(3);
  }
  return bed;
}

double contacts_per_sphere(const Simulation& sim) {
  return (2.0 * static_cast<double>(sim.n_contacts()) + static_cast<double>(sim.n_wall_contacts())) /
         static_cast<double>(sim.state().spheres.size());
}

// The scenario's simulated seconds before the run starts when poured cold (the inserters' longest pour + settle).
Real cold_settle_time(const Scenario& sc) {
  Real t = 0;
  for (const Instance& in : sc.inserters) {
    if (in.params.has("max_settle_time")) t = std::max(t, in.params.real("max_settle_time"));
    else if (in.params.has("count") && in.params.has("rate"))
      t = std::max(t, static_cast<Real>(in.params.integer("count")) / in.params.real("rate") + 1.5);
  }
  return t;
}

// Simulated seconds from the start of the run to the AOR observer's last sample (start + (samples - 1) interval).
Real last_sample_time(const Scenario& sc) {
  for (const Instance& o : sc.observers)
    if (o.type == "aor")
      return o.params.real("start") + static_cast<Real>(o.params.integer("samples") - 1) * o.params.real("interval");
  return sc.run_duration();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Override> sets;
  std::vector<char*> rest{argv[0]};
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--set" && k + 1 < argc) sets.push_back(parse_override(argv[++k]));
    else rest.push_back(argv[k]);
  }
  const int n = static_cast<int>(rest.size());
  check_args(n, rest.data(), {"--scenario", "--bed", "--threads", "--steps", "--warmup"},
             "drum_wheat [--scenario FILE] [--bed FILE] [--threads 1,2] [--steps 3000] [--warmup 300] [--set key=value]...");
  pin_malloc_mmap_threshold();  // as the granum program does
  spdlog::set_level(spdlog::level::warn);
  const fs::path scenario =
      fs::absolute(arg_value(n, rest.data(), "--scenario", std::string(GRANUM_SOURCE_DIR) + "/examples/wheat_drum/base.toml"));
  const std::string bed_arg = arg_value(n, rest.data(), "--bed", "");
  const fs::path bed = bed_arg.empty() ? cached_bed(scenario) : fs::absolute(bed_arg);
  const long steps = std::stol(arg_value(n, rest.data(), "--steps", "3000"));
  const long warmup = std::stol(arg_value(n, rest.data(), "--warmup", "300"));
  const std::vector<long> threads = number_list<long>(arg_value(n, rest.data(), "--threads", "1,2"));
  std::fprintf(stderr, "drum_wheat: %s from the bed %s\n", scenario.c_str(), bed.c_str());
  for (long th : threads) {
    auto rt = runtime();
    std::vector<Override> ov = sets;
    ov.push_back({"start.bed", "\"" + bed.string() + "\""});
    ov.push_back({"simulation.threads", std::to_string(th)});
    Scenario sc0 = load_scenario(scenario, ov, *rt);
    const Real warm_settle = sc0.start.real("settle");  // the scenario's warm settling (its default unless set)
    ov.push_back({"start.settle", "0.0"});
    if (const RegistryEntry* e = rt->registry().find(Kind::contact_model, sc0.contact_type)) contact_law_origin = e->origin;
    // the timed run() covers `steps` steps: its duration in the scenario's own time step
    Real dt = 0;
    {
      BuiltScenario b = build_scenario(sc0, *rt, nullptr);
      Simulation probe(make_simulation_setup(sc0, b));
      dt = probe.dt();
    }
    ov.push_back({"simulation.duration", fmt::format("{:.17g}", dt * static_cast<Real>(steps))});
    Scenario sc = load_scenario(scenario, ov, *rt);
    const std::optional<Bed> b = load_scenario_bed(sc);
    BuiltScenario built = build_scenario(sc, *rt, nullptr);
    SimulationSetup setup = make_simulation_setup(sc, built);
    setup.inserters.clear();
    setup.inserter_names.clear();
    reset_peak_rss();
    Simulation sim(std::move(setup));
    sim.start_from_bed(*b, 0);
    sim.insert_initial();
    sim.steps(warmup);
    const long long rebuilds0 = sim.n_rebuilds();
    const auto t0 = std::chrono::steady_clock::now();
    sim.run();
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t ns = sim.state().spheres.size(), nb = sim.state().bodies.size();
    const double rate = static_cast<double>(ns) * static_cast<double>(steps) / el;
    const double steps_per_s = static_cast<double>(steps) / el;
    std::size_t engine_bytes = 0;
    for (const auto& [k, v] : sim.memory_bytes()) engine_bytes += v;
    const double cold_h = (cold_settle_time(sc0) + sc0.run_duration()) / dt / steps_per_s / 3600;
    const double warm_h = (warm_settle + last_sample_time(sc0)) / dt / steps_per_s / 3600;
    const double cps = contacts_per_sphere(sim), pps = static_cast<double>(sim.n_neighbour_pairs()) / static_cast<double>(ns);
    const double rss = 1024.0 * static_cast<double>(peak_rss_kib()) / static_cast<double>(ns);
    std::printf("drum_wheat %s: %zu seeds, %zu spheres, %ld threads, dt %.3g s, %ld steps in %.2f s: %.0f steps/s = "
                "%.3e sphere-steps/s; %.2f contacts and %.2f candidate pairs per sphere, %lld rebuilds; engine arrays "
                "%.0f B/sphere, peak RSS %.0f B/sphere; the scenario's protocol: %.2f h cold, %.2f h warm to the last "
                "AOR sample\n",
                scenario.filename().c_str(), nb, ns, th, dt, steps, el, steps_per_s, rate, cps, pps,
                sim.n_rebuilds() - rebuilds0, static_cast<double>(engine_bytes) / static_cast<double>(ns), rss, cold_h,
                warm_h);
    std::printf("JSON {\"bench\":\"drum_wheat\",\"scenario\":\"%s\",\"bed_time_s\":%.4f,\"seeds\":%zu,\"spheres\":%zu,"
                "\"threads\":%ld,\"dt\":%.5g,\"steps\":%ld,\"seconds\":%.4f,\"steps_per_s\":%.2f,"
                "\"sphere_steps_per_s\":%.5e,\"contacts_per_sphere\":%.3f,\"pairs_per_sphere\":%.3f,\"rebuilds\":%lld,"
                "\"engine_bytes_per_sphere\":%.1f,\"peak_rss_bytes_per_sphere\":%.1f,\"predicted_cold_run_h\":%.3f,"
                "\"predicted_warm_run_h\":%.3f,\"warm_settle_s\":%.3g,%s}\n",
                scenario.filename().c_str(), b->time, nb, ns, th, dt, steps, el, steps_per_s, rate, cps, pps,
                sim.n_rebuilds() - rebuilds0, static_cast<double>(engine_bytes) / static_cast<double>(ns), rss, cold_h,
                warm_h, warm_settle, builds_json().c_str());
    std::fflush(stdout);
  }
  return 0;
}
