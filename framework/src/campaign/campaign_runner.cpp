#include "granum/campaign/campaign_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <fstream>
#include <stdexcept>

#include "granum/campaign/mpi_context.hpp"
#include "granum/campaign/run_farm.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/core/fnv1a.hpp"
#include "granum/diagnostics.hpp"
#include "granum/io/csv_table.hpp"

namespace granum::campaign {

namespace fs = std::filesystem;

namespace {

std::string point_name(int point, int rep) { return fmt::format("p{:03d}_r{}", point, rep); }

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return o + "\"";
}

// --- the campaign's plan: points in run order, each a farm request ---

// Rounded to 1e-12 of the factor's range: the paper's axial level 0.30 - 2 x 0.15 must be 0, not -5.6e-17 (which
// a parameter declared >= 0 rightly refuses).
double actual_value(const Factor& f, double coded) {
  const double v = 0.5 * (f.low + f.high) + coded * 0.5 * (f.high - f.low);
  const double range = std::abs(f.high - f.low);
  if (!(range > 0)) return v;
  // A power of ten is exact in a double up to 1e22, and an integer divided by it is correctly rounded.
  const double scale = std::pow(10.0, std::min(22.0, std::floor(12.0 - std::log10(range))));
  return std::round(v * scale) / scale + 0.0;  // + 0.0: a level of -0 is written as 0
}

void check_folder(const StudySpec& spec, const CampaignOptions& opt) {
  std::error_code ec;
  if (fs::exists(opt.output, ec) && !fs::is_empty(opt.output, ec) && !opt.resume && !opt.force) {
    throw ConfigError(SourceLocation{spec.file.string(), 0, 0}, "",
                      "campaign folder '" + opt.output.string() +
                          "' is not empty: continue it with --resume, or start over with --force");
  }
}

// The design table, for the record.
std::string design_csv(const StudySpec& spec) {
  std::string d = "std_order,run_order,type";
  for (const auto& f : spec.factors) d += "," + f.name + "_coded," + f.name;
  d += "\n";
  for (std::size_t i = 0; i < spec.design.runs(); ++i) {
    d += fmt::format("{},{},{}", spec.design.std_order[i], spec.design.run_order[i], static_cast<int>(spec.design.type[i]));
    for (std::size_t k = 0; k < spec.factors.size(); ++k) {
      const double c = spec.design.coded(static_cast<long>(i), static_cast<long>(k));
      d += fmt::format(",{:.17g},{:.17g}", c, actual_value(spec.factors[k], c));
    }
    d += "\n";
  }
  return d;
}

// Points in run order; replicates consecutive; all pending.
std::vector<PointResult> plan_points(const StudySpec& spec) {
  std::vector<std::size_t> order(spec.design.runs());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return spec.design.run_order[a] < spec.design.run_order[b]; });
  std::vector<PointResult> points;
  for (std::size_t i : order) {
    for (int r = 1; r <= spec.replicates; ++r) {
      PointResult p;
      p.point = spec.design.std_order[i];
      p.run_order = spec.design.run_order[i];
      p.replicate = r;
      for (std::size_t k = 0; k < spec.factors.size(); ++k)
        p.factors.push_back(actual_value(spec.factors[k], spec.design.coded(static_cast<long>(i), static_cast<long>(k))));
      p.responses.assign(spec.responses.size(), NAN);
      p.status = "pending";
      points.push_back(std::move(p));
    }
  }
  return points;
}

// One point as a farm request: the study's extra sets, then the factors, then the replicate's seed.
RunRequest point_request(const StudySpec& spec, const PointResult& p) {
  RunRequest r;
  r.name = point_name(p.point, p.replicate);
  r.scenario = spec.scenario;
  r.sets = spec.sets;
  for (std::size_t k = 0; k < spec.factors.size(); ++k)
    r.sets.push_back(fmt::format("{}={:.17g}", spec.factors[k].key, p.factors[k]));
  // Every run its own seed: the design's repeated centre points (and replicates) are then independent runs whose
  // scatter is the pure error. With one seed for all, the five centre runs of a CCD are bit-for-bit identical
  // (the engine is deterministic) and the pure error is exactly zero.
  r.sets.push_back(fmt::format("simulation.seed={}", spec.seed + static_cast<long long>(p.point - 1) * spec.replicates +
                                                        p.replicate - 1));
  return r;
}

FarmOptions farm_options(const StudySpec& spec, const CampaignOptions& opt) {
  FarmOptions f;
  f.output = opt.output;
  f.granum_exe = opt.granum_exe;
  f.resume = true;  // a done point is never run again, with --resume or --force alike (as the campaign always did)
  f.jobs = std::max(1, opt.jobs > 0 ? opt.jobs : spec.jobs);
  f.threads_per_run = opt.threads_per_run;
  f.progress = opt.progress;
  for (const auto& r : spec.responses) f.required_results.push_back(r.result);
  return f;
}

void apply_outcome(const StudySpec& spec, const RunOutcome& o, PointResult& p) {
  p.status = o.status;
  p.error = o.error;
  p.wall_time_s = o.wall_time_s;
  p.responses.assign(spec.responses.size(), NAN);
  if (o.status != "done") return;
  for (std::size_t k = 0; k < spec.responses.size(); ++k) {
    const auto it = o.results.find(spec.responses[k].result);
    if (it != o.results.end()) p.responses[k] = it->second;
  }
}

bool complete(const StudySpec& spec, const RunOutcome& o) {
  if (o.status != "done") return false;
  return std::all_of(spec.responses.begin(), spec.responses.end(),
                     [&o](const Response& r) { return o.results.count(r.result) != 0; });
}

// Marks done every point the shared folder holds a complete run of: those finished before (resume) and, under
// MPI, those other ranks finished since. Other points keep what this rank knows (pending, running, its own failures).
void show_done_from_disk(const StudySpec& spec, const std::vector<RunRequest>& requests, const fs::path& out,
                         std::vector<PointResult>& points) {
  const auto outcomes = read_farm_outcomes(requests, out);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (complete(spec, outcomes[i])) apply_outcome(spec, outcomes[i], points[i]);
}

}  // namespace

std::string results_csv(const StudySpec& spec, const std::vector<PointResult>& points) {
  std::string s = "point,run_order,replicate";
  for (const auto& f : spec.factors) s += "," + f.name;
  for (const auto& r : spec.responses) s += "," + r.name;
  s += ",status,error,wall_time_s\n";
  for (const auto& p : points) {
    s += fmt::format("{},{},{}", p.point, p.run_order, p.replicate);
    for (double v : p.factors) s += fmt::format(",{:.17g}", v);
    for (std::size_t k = 0; k < spec.responses.size(); ++k) {
      const double v = k < p.responses.size() ? p.responses[k] : NAN;
      s += std::isfinite(v) ? fmt::format(",{:.17g}", v) : std::string(",");
    }
    s += fmt::format(",{},{},{:.3f}\n", p.status, csv_escape(p.error), p.wall_time_s);
  }
  return s;
}

std::vector<PointResult> read_results(const StudySpec& spec, const fs::path& folder) {
  const auto t = io::CsvTable::read(folder / "results.csv");
  std::vector<PointResult> out;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    PointResult p;
    p.point = static_cast<int>(t.number(i, "point"));
    p.run_order = static_cast<int>(t.number(i, "run_order"));
    p.replicate = static_cast<int>(t.number(i, "replicate"));
    for (const auto& f : spec.factors) p.factors.push_back(t.number(i, f.name));
    p.status = t.string(i, "status");
    for (const auto& r : spec.responses) {
      double v = NAN;
      const auto& cell = t.string(i, r.name);
      if (!cell.empty()) v = t.number(i, r.name);
      p.responses.push_back(v);
    }
    p.error = t.string(i, "error");
    out.push_back(std::move(p));
  }
  return out;
}

// What the campaign's points are made of: the study file, the base scenario file and every override, in order. A
// resume with anything else would fit points of two settings together.
static std::string campaign_fingerprint(const StudySpec& spec) {
  auto text = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
  };
  std::string all = "study\n" + text(spec.file) + "\nscenario " + spec.scenario.string() + "\n" + text(spec.scenario);
  for (const auto& s : spec.sets) all += "\nset " + s;
  return fmt::format("{:016x}", fnv1a64(all));
}

CampaignResult run_campaign(const StudySpec& spec, const CampaignOptions& opt) {
  check_folder(spec, opt);
  {  // a resumed campaign must be the same campaign
    const fs::path fp = opt.output / "campaign.fingerprint";
    const std::string mine = campaign_fingerprint(spec);
    std::error_code ec;
    if (opt.resume && !opt.force && fs::exists(fp, ec)) {
      std::ifstream in(fp);
      std::string theirs;
      in >> theirs;
      if (theirs != mine)
        throw ConfigError(SourceLocation{spec.file.string(), 0, 0}, "",
                          "the campaign folder '" + opt.output.string() + "' was run with another study file, base "
                          "scenario or --set list (fingerprint " + theirs + ", now " + mine + "); resuming would fit "
                          "points of two settings together: use another --output, or --force to start over");
    }
  }
  // No rank writes before every rank has checked the folder: a rank checking late would find the primary's files.
  mpi_barrier();
  const fs::path out = opt.output;
  CampaignResult res;
  res.points = plan_points(spec);
  std::vector<RunRequest> requests;
  for (const auto& p : res.points) requests.push_back(point_request(spec, p));
  const bool one_rank = mpi_size() == 1;
  // One writer for the tables: the primary. With one rank it knows every outcome as it comes; with several it
  // reads the other ranks' finished points back from the shared folder after each of its own.
  if (mpi_primary()) {
    fs::create_directories(out / "points");
    write_file_atomically(out / "campaign.fingerprint", campaign_fingerprint(spec) + "\n");
    write_file_atomically(out / "design.csv", design_csv(spec));
    show_done_from_disk(spec, requests, out, res.points);
    write_file_atomically(out / "results.csv", results_csv(spec, res.points));
  }
  if (spec.warm_start) {
    // One bed for the whole campaign, poured once by a run of the scenario with the study's sets (resumable like
    // the points: done when its results.json exists); every point then starts from it.
    const fs::path bed = fs::absolute(out / "points" / "bed" / "bed.gck").lexically_normal();
    RunRequest b;
    b.name = "bed";
    b.scenario = spec.scenario;
    b.sets = spec.sets;
    b.sets.push_back("start.save_bed=true");
    b.sets.push_back(fmt::format("simulation.duration={:.17g}", spec.bed_duration));
    b.sets.push_back(fmt::format("simulation.seed={}", spec.seed));
    FarmOptions bf = farm_options(spec, opt);
    bf.jobs = 1;
    bf.threads_per_run = 0;
    bf.required_results.clear();
    if (opt.progress) opt.progress("bed: pouring the campaign's bed (points/bed/)");
    const auto bo = run_farm({b}, bf);
    if (bo.front().status != "done" || !fs::exists(bed))
      throw std::runtime_error(  // a runtime failure (exit 3), not bad input
          spec.file.string() + ": the campaign's bed-making run " +
          (bo.front().status != "done" ? "failed: " + bo.front().error
                                       : std::string("wrote no bed (the pour did not finish within [bed] duration; see "
                                                     "points/bed/granum.log)")));
    for (auto& r : requests) r.sets.push_back("start.bed=\"" + bed.string() + "\"");
  }
  FarmOptions farm = farm_options(spec, opt);
  farm.on_started = [&res](std::size_t i) { res.points[i].status = "running"; };
  farm.on_finished = [&](std::size_t i, const RunOutcome& o) {
    if (!mpi_primary()) return;
    apply_outcome(spec, o, res.points[i]);
    if (!one_rank) show_done_from_disk(spec, requests, out, res.points);
    write_file_atomically(out / "results.csv", results_csv(spec, res.points));
  };
  const auto outcomes = run_farm(requests, farm);
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    apply_outcome(spec, outcomes[i], res.points[i]);
    if (outcomes[i].skipped) {
      ++res.skipped;
    } else if (outcomes[i].status == "done") {
      ++res.done;
    } else {
      ++res.failed;
    }
  }
  if (mpi_primary()) write_file_atomically(out / "results.csv", results_csv(spec, res.points));
  return res;
}

}  // namespace granum::campaign
