// The runs of the simulation-backed trace: the measured data read into conditions, and every (condition, variant,
// seed) turned into a `granum run` through the run farm. A run is named by a hash of its scenario and overrides,
// so a run needed twice (by two stages, two traces, or a trace resumed after a kill) is run once.
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "granum/campaign/run_farm.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/diagnostics.hpp"
#include "granum/io/csv_table.hpp"
#include "trace/sim_runs.hpp"

namespace granum::trace::sim {

namespace fs = std::filesystem;

Measured read_measured(const SimTraceSpec& spec) {
  const auto t = io::CsvTable::read(spec.data);
  Measured m;
  const std::size_t ycol = t.column_index(spec.data_response);
  std::vector<std::size_t> cols;
  for (const auto& c : spec.conditions) cols.push_back(t.column_index(c.column));
  for (std::size_t i = 0; i < t.rows(); ++i) {
    std::map<std::string, std::string> v;
    for (std::size_t k = 0; k < cols.size(); ++k) v[spec.conditions[k].column] = t.cell(i, cols[k]);
    const double y = t.number(i, ycol);
    if (!std::isfinite(y)) throw t.error_at(i, ycol, "expected a finite response value");
    std::size_t c = 0;
    while (c < m.values.size() && m.values[c] != v) ++c;
    if (c == m.values.size()) {
      m.values.push_back(v);
      m.y.emplace_back();
    }
    m.y[c].push_back(y);
  }
  if (m.values.empty()) throw io::CsvError(spec.data.string(), 1, 1, "no data rows");
  return m;
}

std::string condition_label(const std::map<std::string, std::string>& v) {
  std::string s;
  for (const auto& [k, x] : v) s += (s.empty() ? "" : ", ") + k + "=" + x;
  return s;
}

namespace {

// A TOML value for an override: numbers and booleans as they are, anything else as a quoted string.
std::string literal(const std::string& v) {
  double d = 0;
  if (io::parse_double(v, d) || v == "true" || v == "false") return v;
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::vector<std::string> condition_sets(const SimTraceSpec& spec, const std::map<std::string, std::string>& values) {
  std::vector<std::string> out;
  for (const auto& col : spec.conditions) {
    const std::string& v = values.at(col.column);
    const auto renamed = col.values.find(v);
    for (const auto& key : col.keys) out.push_back(key + "=" + literal(renamed == col.values.end() ? v : renamed->second));
  }
  return out;
}

std::string number_set(const std::string& key, double v) { return fmt::format("{}={:.17g}", key, v); }

Runner::Runner(const SimTraceSpec& spec, const SimTraceOptions& options) : spec_(spec), options_(options) {}

Eigen::MatrixXd Runner::means(const std::vector<std::vector<std::string>>& conditions,
                              const std::vector<RunVariant>& variants, Noise* noise) {
  std::vector<campaign::RunRequest> requests;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t c = 0; c < conditions.size(); ++c)
      for (int r = 0; r < spec_.replicates; ++r) {
        campaign::RunRequest q;
        q.scenario = spec_.scenario;
        q.sets = spec_.sets;
        q.sets.insert(q.sets.end(), conditions[c].begin(), conditions[c].end());
        q.sets.insert(q.sets.end(), variants[v].sets.begin(), variants[v].sets.end());
        q.sets.push_back(fmt::format("simulation.seed={}", spec_.seed + r));
        std::string key = fs::absolute(spec_.scenario).lexically_normal().string();
        for (const auto& s : q.sets) key += "\n" + s;
        q.name = fmt::format("r{:016x}", fnv1a(key));
        manifest_[q.name] = fmt::format("{},{},{}", variants[v].label, c, spec_.seed + r);
        for (const auto& s : q.sets) manifest_[q.name] += " --set " + s;
        requests.push_back(std::move(q));
      }
  campaign::FarmOptions fo;
  fo.output = spec_.runs;
  fo.granum_exe = options_.granum_exe;
  fo.resume = true;
  fo.jobs = spec_.jobs;
  fo.threads_per_run = spec_.threads;
  fo.progress = options_.progress;
  const auto outcomes = campaign::run_farm(requests, fo);
  write_manifest();

  std::vector<std::string> failed;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(conditions.size()), static_cast<Eigen::Index>(variants.size()));
  std::size_t i = 0;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      std::vector<double> ys;
      for (int r = 0; r < spec_.replicates; ++r, ++i) {
        const auto& o = outcomes[i];
        ++total_;
        o.skipped ? ++reused_ : ++now_;
        auto it = o.results.find(spec_.response);
        if (o.status != "done") {
          failed.push_back(fmt::format("{} ({}): {}", requests[i].name, variants[v].label, o.error));
        } else if (it == o.results.end() || !std::isfinite(it->second)) {
          failed.push_back(fmt::format("{} ({}): result '{}' missing or not finite", requests[i].name,
                                       variants[v].label, spec_.response));
        } else {
          ys.push_back(it->second);
        }
      }
      double mean = 0;
      for (double y : ys) mean += y;
      mean /= static_cast<double>(std::max<std::size_t>(1, ys.size()));
      m(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(v)) = ys.empty() ? NAN : mean;
      if (noise && ys.size() > 1) {
        for (double y : ys) noise->ss += (y - mean) * (y - mean);
        noise->df += static_cast<double>(ys.size() - 1);
      }
    }
  if (!failed.empty()) {
    failed_ += static_cast<int>(failed.size());
    std::string msg = fmt::format("{} of {} trace runs failed (logs in {}/points/; finished runs are reused when the "
                                  "trace is run again):",
                                  failed.size(), requests.size(), spec_.runs.string());
    for (std::size_t k = 0; k < std::min<std::size_t>(failed.size(), 5); ++k) msg += "\n  " + failed[k];
    throw SimulationError(msg);
  }
  return m;
}

void Runner::write_manifest() const {
  std::string s = "run,variant,condition,seed,overrides\n";
  for (const auto& [name, line] : manifest_) s += name + "," + line + "\n";
  fs::create_directories(spec_.runs);
  write_file_atomically(spec_.runs / "manifest.csv", s);
}

}  // namespace granum::trace::sim
