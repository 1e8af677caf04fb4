#include "granum/run/results_file.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "granum/core/atomic_file.hpp"

namespace granum::run {

namespace fs = std::filesystem;

void write_results_file(const fs::path& run_dir, const RunRecord& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["steps"] = r.steps;
  j["simulated_time_s"] = r.simulated_time_s;
  j["dt_s"] = r.dt_s;
  j["wall_time_s"] = r.wall_time_s;
  j["bodies"] = r.bodies;
  j["spheres"] = r.spheres;
  j["state_digest"] = r.state_digest;
  const Provenance& p = r.provenance;
  j["provenance"] = {{"granum_version", p.granum_version},
                     {"git_commit", p.git_commit},
                     {"command_line", p.command_line},
                     {"threads", p.threads},
                     {"seed", p.seed},
                     {"resolved_scenario_fnv1a", p.resolved_scenario_fnv1a},
                     {"engine_build", p.engine_build}};
  if (!r.restarted_from.empty()) j["restarted_from"] = r.restarted_from;
  if (r.warm_start)
    j["warm_start"] = {{"bed", r.warm_start->bed}, {"bed_time_s", r.warm_start->bed_time_s},
                       {"settle_s", r.warm_start->settle_s}};
  j["results"] = nlohmann::json::object();
  for (const auto& [k, v] : r.results) j["results"][k] = v;
  j["failures"] = r.failures;
  write_file_atomically(run_dir / "results.json", j.dump(2) + "\n");
}

std::optional<RunRecord> read_results_file(const fs::path& run_dir) {
  const fs::path f = run_dir / "results.json";
  std::error_code ec;
  if (!fs::is_regular_file(f, ec)) return std::nullopt;
  try {
    std::ifstream in(f);
    const nlohmann::json j = nlohmann::json::parse(in);
    RunRecord r;
    for (const auto& item : j.at("results").items())
      if (item.value().is_number()) r.results[item.key()] = item.value().get<double>();
    r.wall_time_s = j.value("wall_time_s", 0.0);
    r.scenario = j.value("scenario", std::string());
    r.steps = j.value("steps", 0LL);
    r.simulated_time_s = j.value("simulated_time_s", 0.0);
    r.dt_s = j.value("dt_s", 0.0);
    r.bodies = j.value("bodies", std::size_t{0});
    r.spheres = j.value("spheres", std::size_t{0});
    r.state_digest = j.value("state_digest", std::string());
    r.restarted_from = j.value("restarted_from", std::string());
    if (j.contains("failures"))
      for (const auto& f : j.at("failures")) r.failures.push_back(f.get<std::string>());
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace granum::run
