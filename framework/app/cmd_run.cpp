// `granum run` and `granum check`. Nothing is written before the scenario validated completely; the run folder
// then holds the resolved scenario, the log, the observers' files and results.json (each written atomically).
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/engine/simulation.hpp"
#include "granum/scenario/builder.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

void run_usage() {
  fmt::print(stderr,
             "usage: granum run SCENARIO [--set key=value]... [--output DIR] [--force] [--threads N]\n"
             "       granum check SCENARIO [--set key=value]...\n");
}

std::string fmt_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60) : fmt::format("{}m{:02}s", t / 60, t % 60);
}

}  // namespace

int cmd_run(Args& a, bool check_only, spdlog::logger& log) {
  std::string scenario;
  std::vector<Override> overrides;
  std::string output;
  bool force = false;
  int threads = -1;
  while (!a.done()) {
    const std::string s = a.next();
    auto value = [&](const char* opt) {
      if (a.done()) throw ConfigError(SourceLocation{"cli", 0, 0}, opt, std::string("missing value after ") + opt);
      return a.next();
    };
    if (s == "--set") {
      overrides.push_back(parse_override(value("--set")));
    } else if (s.rfind("--set=", 0) == 0) {
      overrides.push_back(parse_override(s.substr(6)));
    } else if (s == "--output" || s == "-o") {
      output = value("--output");
    } else if (s == "--force") {
      force = true;
    } else if (s == "--threads") {
      const std::string v = value("--threads");
      try {
        threads = std::stoi(v);
      } catch (...) {
        threads = -2;
      }
      if (threads < 0) throw ConfigError(SourceLocation{"cli", 0, 0}, "--threads", "expected an integer >= 0");
    } else if (!s.empty() && s[0] == '-') {
      fmt::print(stderr, "granum: unknown option '{}'\n", s);
      run_usage();
      return kBadInput;
    } else if (scenario.empty()) {
      scenario = s;
    } else {
      fmt::print(stderr, "granum: more than one scenario given ('{}', '{}')\n", scenario, s);
      return kBadInput;
    }
  }
  if (scenario.empty()) {
    run_usage();
    return kBadInput;
  }
  if (threads >= 0) overrides.push_back({"simulation.threads", std::to_string(threads)});

  auto rt = make_runtime();
  Scenario sc = load_scenario(scenario, overrides, *rt);
  BuiltScenario built = build_scenario(sc, *rt, &log);

  fs::path out_dir;
  if (!check_only) {
    out_dir = output.empty() ? fs::path("granum_run_" + fs::path(scenario).stem().string()) : fs::path(output);
    std::error_code ec;
    if (fs::exists(out_dir, ec) && !fs::is_empty(out_dir, ec)) {
      if (!force) {
        fmt::print(stderr,
                   "error: output folder '{}' is not empty; choose another with --output or overwrite with --force\n",
                   out_dir.string());
        return kBadInput;
      }
    }
  }

  SimulationSetup setup;
  setup.materials = sc.materials;
  setup.interactions = sc.interactions;
  setup.shapes = std::move(built.shapes);
  setup.contact = std::move(built.contact);
  setup.walls = std::move(built.walls);
  setup.wall_names = std::move(built.wall_names);
  setup.integrator = std::move(built.integrator);
  setup.observers = std::move(built.observers);
  setup.observer_names = std::move(built.observer_names);
  setup.inserters = std::move(built.inserters);
  if (sc.dt.rayleigh) {
    setup.dt_rayleigh_fraction = sc.dt.value;
  } else {
    setup.dt = sc.dt.value;
  }
  setup.duration = sc.simulation.real("duration");
  setup.gravity = sc.simulation.vec3("gravity");
  setup.seed = static_cast<std::uint64_t>(sc.simulation.integer("seed"));
  setup.threads = static_cast<int>(sc.simulation.integer("threads"));
  setup.skin = sc.simulation.real("skin");
  setup.cell_size = sc.simulation.real("cell_size");
  setup.progress_interval_s = sc.simulation.real("progress_interval");

  if (check_only) {
    setup.log = &log;
    Simulation sim(std::move(setup));  // validates dt against the Rayleigh time, mixes the pair table
    fmt::print("{}: OK ({} shape classes, {} walls, {} observers; dt = {:.3g} s = {:.0f} % of the Rayleigh time)\n",
               scenario, sim.shapes().size(), sim.walls().size(), sc.observers.size(), sim.dt(),
               100.0 * sim.dt() / sim.rayleigh_time());
    return kOk;
  }

  fs::create_directories(out_dir);
  write_file_atomically(out_dir / "scenario.resolved.toml", sc.resolved_toml());
  // Log to the terminal and to the run folder.
  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((out_dir / "granum.log").string(), true);
  log.sinks().push_back(file_sink);
  log.info("granum run {} -> {}", scenario, out_dir.string());
  setup.log = &log;
  setup.output_dir = out_dir;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  setup.progress = [&log, tty](const Progress& p) {
    const std::string line =
        fmt::format("t = {:.3f} / {:.3f} s  step {}  {:.0f} steps/s  {} contacts  ETA {}", p.time, p.end_time, p.step,
                    p.steps_per_s, p.n_contacts, fmt_duration(p.eta_s));
    if (tty) {
      fmt::print(stderr, "\r{}   ", line);
      std::fflush(stderr);
    } else {
      log.info("{}", line);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(std::move(setup));
  sim.insert_initial();
  log.info("inserted {} bodies ({} spheres) at t = {:.3f} s", sim.state().bodies.size(), sim.state().spheres.size(),
           sim.time());
  sim.run();
  if (tty) fmt::print(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json res;
  res["scenario"] = scenario;
  res["steps"] = sim.step_count();
  res["simulated_time_s"] = sim.time();
  res["dt_s"] = sim.dt();
  res["wall_time_s"] = wall;
  res["bodies"] = sim.state().bodies.size();
  res["spheres"] = sim.state().spheres.size();
  nlohmann::json named = nlohmann::json::object();
  for (const auto& [k, v] : sim.results()) named[k] = v;
  res["results"] = named;
  const auto failures = sim.failures();
  res["failures"] = failures;
  write_file_atomically(out_dir / "results.json", res.dump(2) + "\n");
  fmt::print("results ({}):\n", (out_dir / "results.json").string());
  for (const auto& [k, v] : sim.results()) fmt::print("  {:<32} {:.6g}\n", k, v);
  fmt::print("run folder: {}\n", out_dir.string());
  if (!failures.empty()) {
    for (const auto& f : failures) fmt::print(stderr, "error: check failed: {}\n", f);
    return kRuntimeFailure;
  }
  return kOk;
}

}  // namespace granum::cli
