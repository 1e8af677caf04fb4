// `granum run` and `granum check`. Nothing is written before the scenario validated completely; the run folder
// then holds the resolved scenario, the log, the observers' files and results.json (each written atomically).
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/core/fnv1a.hpp"
#include "granum/engine/build_isa.hpp"
#include "granum/engine/checkpoint.hpp"
#include "granum/engine/simulation.hpp"
#include "granum/version.hpp"
#include "granum/scenario/builder.hpp"
#include "granum/scenario/warm_start.hpp"

namespace granum::cli {

namespace fs = std::filesystem;

namespace {

void run_usage(std::FILE* to = stderr) {
  fmt::print(to,
             "usage: granum run SCENARIO [--set key=value]... [--bed BED] [--output DIR] [--force] [--threads N]\n"
             "       granum run --restart CHECKPOINT [--output DIR] [--force] [--threads N]\n"
             "       granum check SCENARIO [--set key=value]...\n");
}

std::string fmt_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60) : fmt::format("{}m{:02}s", t / 60, t % 60);
}

// The resolved scenario without comment lines (they name the file as typed, which may differ on restart).
std::string without_comments(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0) out += line + "\n";
  return out;
}

// Writes checkpoints into `dir`, keeping the newest `keep`; remembers the last one for error messages.
struct CheckpointWriter {
  fs::path dir;
  int keep = 2;
  CheckpointHeader header;
  spdlog::logger* log = nullptr;
  std::vector<fs::path> written;

  void operator()(const Simulation& sim) {
    header.step = sim.step_count();
    header.time = sim.time();
    const fs::path file = dir / fmt::format("step_{:012d}.gck", sim.step_count());
    const auto t0 = std::chrono::steady_clock::now();
    write_checkpoint(file, header, sim);
    written.push_back(file);
    while (written.size() > static_cast<std::size_t>(keep)) {
      std::error_code ec;
      fs::remove(written.front(), ec);
      written.erase(written.begin());
    }
    if (log)
      log->info("checkpoint {} (t = {:.4f} s, {:.1f} MB, {:.2f} s)", file.string(), sim.time(),
                static_cast<double>(fs::file_size(file)) / 1e6,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
};

// What a run will cost: bodies, spheres, steps, and a wall-time estimate at the rate drum_wheat measured on the
// paper's drum with 2 threads on the development machine (docs/performance.md); other machines scale it.
void print_cost(const Scenario& sc, const Simulation& sim, bool warm) {
  constexpr double kMeasuredRate = 2.4e7;  // sphere-steps/s, drum_wheat, 2 threads (docs/performance.md)
  long long bodies = 0;
  Real settle = 0;
  for (const Instance& in : sc.inserters) {
    if (in.params.has("count")) bodies += in.params.integer("count");
    if (in.params.has("settle_energy_per_body") && !(in.params.real("settle_energy_per_body") > 0)) continue;  // no settling
    if (in.params.has("max_settle_time")) settle = std::max(settle, in.params.real("max_settle_time"));
    else if (in.params.has("count") && in.params.has("rate"))
      settle = std::max(settle, static_cast<Real>(in.params.integer("count")) / in.params.real("rate") + 1.5);
  }
  if (warm) settle = sc.start.real("settle");
  double spheres_per_body = 0, weight = 0;
  for (const auto& e : sim.shapes()) {
    spheres_per_body += e.fraction * static_cast<double>(e.shape.radii.size());
    weight += e.fraction;
  }
  if (weight > 0) spheres_per_body /= weight;
  const double spheres = static_cast<double>(bodies) * spheres_per_body;
  const double steps = (settle + sc.run_duration()) / sim.dt();
  fmt::print("cost: {} bodies, about {:.0f} spheres; {:.3g} steps ({:.3g} s {} + {:.3g} s {}) at dt = {:.3g} s; about {} "
             "of wall time at {:.2g} sphere-steps/s (drum_wheat, 2 threads, docs/performance.md)\n",
             bodies, spheres, steps, settle, warm ? "warm settling" : "pour and settle (at most)", sc.run_duration(),
             sc.duration.automatic ? "run (at most: duration = auto)" : "run", sim.dt(),
             fmt_duration(spheres * steps / kMeasuredRate), kMeasuredRate);
}

// RUN/bed.gck: a checkpoint of the poured bed, for warm starts (granum/engine/bed.hpp).
// What every checkpoint of this run (and its bed) says about where it came from.
CheckpointHeader run_header(const fs::path& out_dir, const std::string& scenario, const std::vector<Override>& overrides,
                            const Scenario& sc) {
  CheckpointHeader h;
  h.granum_version = GRANUM_VERSION_STRING;
  h.run_dir = fs::absolute(out_dir).lexically_normal().string();
  h.scenario = fs::absolute(scenario).lexically_normal().string();
  for (const auto& o : overrides) h.overrides.push_back(o.key + "=" + o.value);
  h.resolved_scenario = sc.resolved_toml();
  return h;
}

void save_bed(const fs::path& out_dir, const std::string& scenario, const std::vector<Override>& overrides,
              const Scenario& sc, const Simulation& sim, spdlog::logger& log) {
  CheckpointHeader h = run_header(out_dir, scenario, overrides, sc);
  h.step = sim.step_count();
  h.time = sim.time();
  write_checkpoint(out_dir / "bed.gck", h, sim);
  log.info("bed for warm starts: {} (t = {:.4f} s, {} bodies)", (out_dir / "bed.gck").string(), sim.time(),
           sim.state().bodies.size());
}

}  // namespace

int cmd_run(Args& a, bool check_only, spdlog::logger& log) {
  std::string command_line = "granum";
  for (const auto& item : a.items) command_line += " " + item;
  std::string scenario;
  std::vector<Override> overrides;
  std::string output, restart;
  bool force = false;
  int threads = -1;
  while (!a.done()) {
    const std::string s = a.next();
    auto value = [&](const char* opt) {
      if (a.done()) throw ConfigError(SourceLocation{"cli", 0, 0}, opt, std::string("missing value after ") + opt);
      return a.next();
    };
    if (s == "--help" || s == "-h") {
      run_usage(stdout);
      return kOk;
    }
    if (s == "--set") {
      overrides.push_back(parse_override(value("--set")));
    } else if (s.rfind("--set=", 0) == 0) {
      overrides.push_back(parse_override(s.substr(6)));
    } else if (s == "--bed" && !check_only) {
      // the same as --set start.bed="BED", as an absolute path (a --set path is relative to the scenario)
      const std::string bed = fs::absolute(value("--bed")).lexically_normal().string();
      overrides.push_back({"start.bed", nlohmann::json(bed).dump()});
    } else if (s == "--output" || s == "-o") {
      output = value("--output");
    } else if (s == "--restart" && !check_only) {
      restart = value("--restart");
    } else if (s == "--force") {
      force = true;
    } else if (s == "--threads") {
      const std::string v = value("--threads");
      try {
        threads = std::stoi(v);
      } catch (...) {
        threads = -2;
      }
      if (threads < 0 || threads > 1024)
        throw ConfigError(SourceLocation{"cli", 0, 0}, "--threads", "expected an integer from 0 (all usable CPUs) to 1024");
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
  CheckpointFile ck;
  if (!restart.empty()) {
    if (!scenario.empty() || !overrides.empty()) {
      fmt::print(stderr, "error: --restart continues the checkpoint's own scenario and overrides; give neither a "
                         "scenario nor --set (only --output, --force and --threads)\n");
      return kBadInput;
    }
    try {
      ck = read_checkpoint(restart);
    } catch (const CheckpointError& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return kBadInput;
    }
    scenario = ck.header.scenario;
    for (const auto& o : ck.header.overrides) overrides.push_back(parse_override(o));
  }
  if (scenario.empty()) {
    run_usage();
    return kBadInput;
  }
  // threads never change results; on restart they are set after the scenario comparison
  if (threads >= 0 && restart.empty()) overrides.push_back({"simulation.threads", std::to_string(threads)});

  auto rt = make_runtime();
  Scenario sc = load_scenario(scenario, overrides, *rt);
  if (!restart.empty() && without_comments(sc.resolved_toml()) != without_comments(ck.header.resolved_scenario)) {
    fmt::print(stderr,
               "error: {}: the scenario '{}' (or a file it extends or a plugin default) changed since the checkpoint "
               "was written; the run cannot continue bit for bit. The checkpoint's scenario is in {}\n",
               restart, scenario, (fs::path(ck.header.run_dir) / "scenario.resolved.toml").string());
    return kBadInput;
  }
  const std::optional<Bed> bed = load_scenario_bed(sc);  // before anything is written: a bad bed is bad input
  BuiltScenario built = build_scenario(sc, *rt, &log);
  if (bed)
    if (const std::string why = bed_shape_mismatch(*bed, built.shapes); !why.empty())
      sc.start.fail("bed", bed->file.string() + ": " + why);

  fs::path out_dir;
  bool replace_folder = false;
  if (!check_only) {
    if (!restart.empty() && output.empty()) {
      out_dir = ck.header.run_dir;  // continue in the run's own folder
    } else {
      out_dir = output.empty() ? fs::path("granum_run_" + fs::path(scenario).stem().string()) : fs::path(output);
      std::error_code ec;
      if (fs::exists(out_dir, ec) && !fs::is_empty(out_dir, ec)) {
        if (!force) {
          fmt::print(stderr,
                     "error: output folder '{}' is not empty; choose another with --output or overwrite with --force\n",
                     out_dir.string());
          return kBadInput;
        }
        // --force replaces a run folder as a whole (no stale pictures, frames or results beside the new run), and
        // only a run folder: a mistyped --output must not empty an unrelated one
        const bool run_folder = fs::exists(out_dir / "scenario.resolved.toml", ec) || fs::exists(out_dir / "results.json", ec) ||
                                fs::exists(out_dir / "granum.log", ec);
        if (!run_folder) {
          fmt::print(stderr, "error: --force replaces Granum run folders only, and '{}' is not one (no "
                             "scenario.resolved.toml, results.json or granum.log); choose another --output\n",
                     out_dir.string());
          return kBadInput;
        }
        replace_folder = true;
      }
    }
  }

  SimulationSetup setup = make_simulation_setup(sc, built);
  if (threads >= 0) setup.threads = threads;
  if (bed) {  // the bodies come from the bed; a restart of a warm-started run is built the same way
    setup.inserters.clear();
    setup.inserter_names.clear();
  }

  if (check_only) {
    setup.log = &log;
    Simulation sim(std::move(setup));  // validates dt against the Rayleigh time, mixes the pair table
    fmt::print("{}: OK ({} shape classes, {} walls, {} observers; dt = {:.3g} s = {:.0f} % of the Rayleigh time)\n",
               scenario, sim.shapes().size(), sim.walls().size(), sc.observers.size(), sim.dt(),
               100.0 * sim.dt() / sim.rayleigh_time());
    print_cost(sc, sim, bed.has_value());
    return kOk;
  }

  if (replace_folder)  // the scenario, the bed and the setup are valid: only now is the old run removed
    for (const auto& e : fs::directory_iterator(out_dir)) fs::remove_all(e.path());
  fs::create_directories(out_dir);
  if (restart.empty() || !fs::exists(out_dir / "scenario.resolved.toml"))
    write_file_atomically(out_dir / "scenario.resolved.toml", sc.resolved_toml());
  // Log to the terminal and to the run folder (appended to on restart).
  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((out_dir / "granum.log").string(),
                                                                       restart.empty());
  log.sinks().push_back(file_sink);
  log.flush_on(spdlog::level::trace);  // every line on disk at once: a killed run's log is complete up to its end
  if (restart.empty())
    log.info("granum run {} -> {}", scenario, out_dir.string());
  else
    log.info("granum run --restart {} (step {}, t = {:.4f} s) -> {}", restart, ck.header.step, ck.header.time,
             out_dir.string());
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
  auto writer = std::make_shared<CheckpointWriter>();
  if (setup.checkpoint_interval > 0) {
    writer->dir = out_dir / sc.checkpoint.string("directory");
    writer->keep = static_cast<int>(sc.checkpoint.integer("keep"));
    writer->log = &log;
    writer->header = run_header(out_dir, scenario, overrides, sc);
    fs::create_directories(writer->dir);
    if (!restart.empty()) {  // the checkpoints already there count against `keep`
      for (const auto& e : fs::directory_iterator(writer->dir))
        if (e.path().extension() == ".gck" && e.path().filename().string() <= fmt::format("step_{:012d}.gck", ck.header.step))
          writer->written.push_back(e.path());
      std::sort(writer->written.begin(), writer->written.end());
    }
    setup.checkpoint = [writer](const Simulation& s) { (*writer)(s); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(std::move(setup));
  try {
    if (!restart.empty()) {
      ByteReader r(ck.state);
      try {
        sim.load_state(r);
      } catch (const CheckpointError& e) {
        fmt::print(stderr, "error: {}: {}\n", restart, e.what());
        return kBadInput;
      }
    }
    if (bed && restart.empty()) {
      try {
        sim.start_from_bed(*bed, sc.start.real("settle"), sc.start.real("perturb"));
      } catch (const CheckpointError& e) {
        sc.start.fail("bed", bed->file.string() + ": " + e.what());
      }
      log.info("warm start from {} (t = {:.4f} s, {} bodies, {} spheres; contact history dropped); settling {:g} s "
               "with this scenario's parameters",
               bed->file.string(), bed->time, sim.state().bodies.size(), sim.state().spheres.size(),
               sc.start.real("settle"));
    }
    sim.insert_initial();
    if (!bed && (restart.empty() || ck.header.step == 0))
      log.info("{} {} bodies ({} spheres) at t = {:.3f} s{}", sim.pouring() ? "so far" : "inserted",
               sim.state().bodies.size(), sim.state().spheres.size(), sim.time(),
               sim.pouring() ? "; the pour goes on into the run" : "");
    // the bed is written once the pour is over: after settling, or at the end of the run when pouring went on
    const bool bed_now = sc.start.boolean("save_bed") && restart.empty() && !sim.pouring() && sim.step_count() > 0;
    if (bed_now) save_bed(out_dir, scenario, overrides, sc, sim, log);
    sim.run();
    if (sc.start.boolean("save_bed") && !bed_now && (restart.empty() || !fs::exists(out_dir / "bed.gck"))) {
      if (sim.pouring())
        log.warn("start.save_bed: the pour is not finished at the end of the run; no bed written");
      else
        save_bed(out_dir, scenario, overrides, sc, sim, log);
    }
  } catch (const SimulationError& e) {
    if (tty) fmt::print(stderr, "\n");
    log.error("simulation failed: {}", e.what());
    if (!writer->written.empty())
      log.error("last good checkpoint: {} (granum run --restart {})", writer->written.back().string(),
                writer->written.back().string());
    throw;
  }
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
  res["state_digest"] = fmt::format("{:016x}", sim.state_digest());
  res["provenance"] = {{"granum_version", GRANUM_VERSION_STRING},
                       {"git_commit", GRANUM_GIT_COMMIT},
                       {"command_line", command_line},
                       {"threads", sim.threads()},
                       {"seed", sc.simulation.integer("seed")},
                       {"resolved_scenario_fnv1a", fmt::format("{:016x}", fnv1a64(sc.resolved_toml()))},
                       {"engine_build", engine_isa()}};
  if (!restart.empty()) res["restarted_from"] = restart;
  if (bed) {
    res["warm_start"] = {{"bed", bed->file.string()}, {"bed_time_s", bed->time},
                         {"settle_s", sc.start.real("settle")}};
  }
  nlohmann::json named = nlohmann::json::object();
  for (const auto& [k, v] : sim.results()) named[k] = v;
  res["results"] = named;
  auto failures = sim.failures();
  if (sim.pouring())  // the run ended before its pour: nothing measured on it describes a bed
    failures.push_back(fmt::format("the run ended at t = {:.4g} s while still pouring ({} bodies in); make the run "
                                   "longer, the pour faster or the count smaller",
                                   sim.time(), sim.state().bodies.size()));
  res["failures"] = failures;
  write_file_atomically(out_dir / "results.json", res.dump(2) + "\n");
  fmt::print("results ({}):\n", (out_dir / "results.json").string());
  for (const auto& [k, v] : sim.results()) fmt::print("  {:<32} {:.6g}\n", k, v);
  fmt::print("state digest: {:016x}\n", sim.state_digest());
  fmt::print("run folder: {}\n", out_dir.string());
  if (!failures.empty()) {
    for (const auto& f : failures) fmt::print(stderr, "error: check failed: {}\n", f);
    return kRuntimeFailure;
  }
  return kOk;
}

}  // namespace granum::cli
