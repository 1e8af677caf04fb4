#include "granum/campaign/campaign_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "granum/core/atomic_file.hpp"
#include "granum/diagnostics.hpp"
#include "granum/io/csv_table.hpp"

extern char** environ;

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

// A point is done when its run folder holds a results.json with every response.
bool read_point(const StudySpec& spec, const fs::path& run_dir, PointResult& r) {
  const fs::path f = run_dir / "results.json";
  std::error_code ec;
  if (!fs::exists(f, ec)) return false;
  try {
    std::ifstream in(f);
    nlohmann::json j = nlohmann::json::parse(in);
    r.responses.clear();
    for (const auto& resp : spec.responses) {
      const auto& res = j.at("results");
      if (!res.contains(resp.result)) {
        r.status = "failed";
        r.error = "result '" + resp.result + "' not produced by the run (check the observers)";
        r.responses.assign(spec.responses.size(), NAN);
        return true;
      }
      r.responses.push_back(res.at(resp.result).get<double>());
    }
    r.wall_time_s = j.value("wall_time_s", 0.0);
    r.status = "done";
    if (j.contains("failures") && !j["failures"].empty()) {
      r.status = "failed";
      r.error = j["failures"][0].get<std::string>();
    }
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable = not done (the run was killed before the atomic rename could not happen)
  }
}

std::string tail_of(const fs::path& log, std::size_t max_chars = 400) {
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  // Keep the last error line if there is one, else the tail.
  const auto pos = s.rfind("error:");
  if (pos != std::string::npos) s = s.substr(pos);
  if (s.size() > max_chars) s = s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  for (auto& c : s)
    if (c == '\n') c = ' ';
  return s;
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

CampaignResult run_campaign(const StudySpec& spec, const CampaignOptions& opt) {
  CampaignResult res;
  const fs::path out = opt.output;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec) && !opt.resume && !opt.force) {
    throw ConfigError(SourceLocation{spec.file.string(), 0, 0}, "",
                      "campaign folder '" + out.string() +
                          "' is not empty: continue it with --resume, or start over with --force");
  }
  fs::create_directories(out / "points");

  // The design table, for the record.
  {
    std::string d = "std_order,run_order,type";
    for (const auto& f : spec.factors) d += "," + f.name + "_coded," + f.name;
    d += "\n";
    for (std::size_t i = 0; i < spec.design.runs(); ++i) {
      d += fmt::format("{},{},{}", spec.design.std_order[i], spec.design.run_order[i], static_cast<int>(spec.design.type[i]));
      for (std::size_t k = 0; k < spec.factors.size(); ++k) {
        const double c = spec.design.coded(static_cast<long>(i), static_cast<long>(k));
        const auto& f = spec.factors[k];
        d += fmt::format(",{:.17g},{:.17g}", c, 0.5 * (f.low + f.high) + c * 0.5 * (f.high - f.low));
      }
      d += "\n";
    }
    write_file_atomically(out / "design.csv", d);
  }

  // Points in run order; replicates consecutive.
  std::vector<std::size_t> order(spec.design.runs());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return spec.design.run_order[a] < spec.design.run_order[b]; });
  for (std::size_t i : order) {
    for (int r = 1; r <= spec.replicates; ++r) {
      PointResult p;
      p.point = spec.design.std_order[i];
      p.run_order = spec.design.run_order[i];
      p.replicate = r;
      for (std::size_t k = 0; k < spec.factors.size(); ++k) {
        const auto& f = spec.factors[k];
        p.factors.push_back(0.5 * (f.low + f.high) +
                            spec.design.coded(static_cast<long>(i), static_cast<long>(k)) * 0.5 * (f.high - f.low));
      }
      p.responses.assign(spec.responses.size(), NAN);
      p.status = "pending";
      res.points.push_back(std::move(p));
    }
  }
  // Resume: what is already done stays done.
  std::vector<std::size_t> todo;
  for (std::size_t n = 0; n < res.points.size(); ++n) {
    auto& p = res.points[n];
    const fs::path dir = out / "points" / point_name(p.point, p.replicate);
    if (read_point(spec, dir, p) && p.status == "done") {
      ++res.skipped;
    } else {
      p.status = "pending";
      p.error.clear();
      todo.push_back(n);
    }
  }
  write_file_atomically(out / "results.csv", results_csv(spec, res.points));

  const int jobs = std::max(1, opt.jobs > 0 ? opt.jobs : spec.jobs);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = opt.threads_per_run > 0 ? opt.threads_per_run : std::max(1, cores / jobs);
  std::map<pid_t, std::size_t> running;
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  std::size_t next = 0;
  const auto t0 = std::chrono::steady_clock::now();
  int finished_now = 0;

  auto launch = [&](std::size_t n) {
    auto& p = res.points[n];
    const std::string name = point_name(p.point, p.replicate);
    const fs::path dir = out / "points" / name;
    std::vector<std::string> args = {opt.granum_exe.string(), "run", spec.scenario.string(), "--output", dir.string(),
                                     "--force", "--threads", std::to_string(threads)};
    for (const auto& s : spec.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    for (std::size_t k = 0; k < spec.factors.size(); ++k) {
      args.push_back("--set");
      args.push_back(fmt::format("{}={:.17g}", spec.factors[k].key, p.factors[k]));
    }
    args.push_back("--set");
    args.push_back(fmt::format("simulation.seed={}", spec.seed + p.replicate - 1));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string log = (out / "points" / (name + ".log")).string();
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw SimulationError("cannot start " + opt.granum_exe.string() + ": " + std::strerror(rc));
    running[pid] = n;
    started[pid] = std::chrono::steady_clock::now();
    p.status = "running";
  };

  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) launch(todo[next++]);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t n = it->second;
    running.erase(it);
    auto& p = res.points[n];
    const std::string name = point_name(p.point, p.replicate);
    const fs::path dir = out / "points" / name;
    const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (read_point(spec, dir, p) && p.status == "done" && exited_ok) {
      ++res.done;
    } else {
      p.status = "failed";
      if (p.error.empty()) {
        p.error = WIFSIGNALED(status) ? fmt::format("killed by signal {}", WTERMSIG(status))
                                      : fmt::format("exit code {}: {}", WEXITSTATUS(status),
                                                    tail_of(out / "points" / (name + ".log")));
      }
      p.responses.assign(spec.responses.size(), NAN);
      ++res.failed;
    }
    p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started[pid]).count();
    ++finished_now;
    write_file_atomically(out / "results.csv", results_csv(spec, res.points));
    if (opt.progress) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t left = todo.size() - static_cast<std::size_t>(finished_now);
      const double eta = el / finished_now * static_cast<double>(left);
      opt.progress(fmt::format("[{}/{}] {} {}{} — {:.1f} s; ETA {:.0f} s", res.skipped + finished_now,
                               res.points.size(), name, p.status, p.error.empty() ? "" : " (" + p.error + ")",
                               p.wall_time_s, eta));
    }
  }
  return res;
}

}  // namespace granum::campaign
