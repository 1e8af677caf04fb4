// The run farm (granum/campaign/run_farm.hpp): every request a `granum run` child process with its own folder and
// log; a run is done when its results.json says so. Under MPI each rank runs the requests dealt to it, then all
// ranks read every outcome back from the shared folder.
#include "granum/campaign/run_farm.hpp"

#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "granum/campaign/mpi_context.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/diagnostics.hpp"
#include "granum/run/farm_child.hpp"
#include "granum/run/results_file.hpp"

extern char** environ;

namespace granum::campaign {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

fs::path run_dir(const fs::path& output, const RunRequest& r) { return output / "points" / r.name; }
fs::path log_file(const fs::path& output, const RunRequest& r) { return output / "points" / (r.name + ".log"); }
// The farm's own record of a finished run: it also holds the outcome of a run that never wrote results.json
// (refused scenario, crash), which the other ranks could not learn otherwise.
fs::path record_file(const fs::path& output, const RunRequest& r) {
  return output / "points" / (r.name + ".outcome.json");
}

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

// Names become file names next to each other: plain characters only, and none that could be another's log or record.
bool valid_name(const std::string& n) {
  if (n.empty() || n == "." || n == ".." || ends_with(n, ".log") || ends_with(n, ".outcome.json")) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
  });
}

void check_requests(const std::vector<RunRequest>& requests) {
  std::set<std::string> seen;
  for (const auto& r : requests) {
    if (!valid_name(r.name))
      throw std::invalid_argument("run farm: request name '" + r.name + "' must be [A-Za-z0-9_.-] (not .log/.outcome.json)");
    if (!seen.insert(r.name).second) throw std::invalid_argument("run farm: two requests are named '" + r.name + "'");
  }
}

// Marks a run failed when one of the results the caller needs is missing; true when it did.
bool lacks_required(const std::vector<std::string>& required, RunOutcome& o) {
  for (const auto& key : required) {
    if (o.results.count(key) != 0) continue;
    o.status = "failed";
    o.error = "result '" + key + "' not produced by the run (check the observers)";
    return true;
  }
  return false;
}

bool already_done(const FarmOptions& opt, const RunRequest& r, RunOutcome& o) {
  if (!read_run_outcome(run_dir(opt.output, r), o)) return false;
  return o.status == "done" && !lacks_required(opt.required_results, o);
}

void write_record(const fs::path& file, const RunOutcome& o) {
  nlohmann::json j;
  j["status"] = o.status;
  j["error"] = o.error;
  j["wall_time_s"] = o.wall_time_s;
  j["rank"] = o.rank;
  j["results"] = o.results;  // doubles are written shortest-round-trip: read back bit for bit
  write_file_atomically(file, j.dump(2) + "\n");
}

bool read_record(const fs::path& file, RunOutcome& o) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  try {
    std::ifstream in(file);
    const auto j = nlohmann::json::parse(in);
    RunOutcome r;
    r.status = j.at("status").get<std::string>();
    r.error = j.value("error", std::string());
    r.wall_time_s = j.value("wall_time_s", 0.0);
    r.rank = j.value("rank", 0);
    r.results = j.at("results").get<std::map<std::string, double>>();
    o = std::move(r);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// The launcher's variables tell a process it is an MPI rank; a `granum run` child must not believe that.
bool launcher_variable(std::string_view kv) {
  static constexpr std::string_view prefixes[] = {"OMPI_", "PMIX_", "PMI_", "OPAL_", "HYDRA_", "HYDI_", "MPI_LOCAL"};
  return std::any_of(std::begin(prefixes), std::end(prefixes), [kv](std::string_view p) { return kv.starts_with(p); });
}

// This process's environment without the MPI launcher's variables, as posix_spawn wants it.
class ChildEnvironment {
 public:
  ChildEnvironment() {
    for (char** e = environ; e != nullptr && *e != nullptr; ++e)
      if (!launcher_variable(*e) && !std::string_view(*e).starts_with(run::kFarmParentVariable)) vars_.emplace_back(*e);
    // the runs die with this process (granum/run/farm_child.hpp): a killed campaign leaves none going
    vars_.push_back(std::string(run::kFarmParentVariable) + "=" + std::to_string(::getpid()));
    for (auto& v : vars_) ptrs_.push_back(v.data());
    ptrs_.push_back(nullptr);
  }
  char** envp() { return ptrs_.data(); }

 private:
  std::vector<std::string> vars_;
  std::vector<char*> ptrs_;
};

// Cores this process may run on: mpirun may bind a rank to a few, and its runs inherit that mask.
int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int threads_per_run(const FarmOptions& opt) {
  if (opt.threads_per_run > 0) return opt.threads_per_run;
  return std::max(1, usable_cores() / std::max(1, opt.jobs));
}

std::vector<std::string> run_arguments(const RunRequest& r, const FarmOptions& opt, int threads) {
  std::vector<std::string> args = {opt.granum_exe.string(), "run", r.scenario.string(), "--output",
                                   run_dir(opt.output, r).string(), "--force", "--threads", std::to_string(threads)};
  for (const auto& s : r.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

// Starts one run with stdout and stderr into its log and stdin from /dev/null.
pid_t spawn_run(std::vector<std::string> args, char** envp, const fs::path& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log_path = log.string();
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 34))
  // The child must not keep this process's other descriptors (an MPI rank's sockets and shared memory).
  posix_spawn_file_actions_addclosefrom_np(&fa, STDERR_FILENO + 1);
#endif
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw SimulationError("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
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

struct Active {
  pid_t pid = 0;
  std::size_t index = 0;
  Clock::time_point start;
};

struct Reaped {
  std::size_t slot = 0;
  bool known = true;  // false when the exit status was lost (the child was reaped elsewhere)
  int status = 0;
};

// Polls this farm's own children only, never waitpid(-1): a library in the same process (MPI) may have children
// of its own, and a child reaped here by mistake would be lost to it.
Reaped wait_any(const std::vector<Active>& active) {
  for (;;) {
    for (std::size_t k = 0; k < active.size(); ++k) {
      int status = 0;
      const pid_t r = ::waitpid(active[k].pid, &status, WNOHANG);
      if (r == active[k].pid) return {k, true, status};
      if (r < 0 && errno != EINTR) return {k, false, 0};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Judges a finished run: done only with a complete results.json and a clean exit.
RunOutcome judge_run(const FarmOptions& opt, const RunRequest& r, const Reaped& w) {
  RunOutcome o;
  const bool read = read_run_outcome(run_dir(opt.output, r), o);
  if (read && o.status == "done") lacks_required(opt.required_results, o);
  const bool exited_ok = !w.known || (WIFEXITED(w.status) && WEXITSTATUS(w.status) == 0);
  if (read && o.status == "done" && exited_ok) return o;
  o.status = "failed";
  if (!o.error.empty()) return o;
  if (!w.known) {
    o.error = "exit status lost and no complete results.json";
  } else if (WIFSIGNALED(w.status)) {
    o.error = fmt::format("killed by signal {}", WTERMSIG(w.status));
  } else {
    o.error = fmt::format("exit code {}: {}", WEXITSTATUS(w.status), tail_of(log_file(opt.output, r)));
  }
  return o;
}

// Progress lines of one rank: "[k/n] name status — wall; ETA", prefixed by the rank when there are several.
struct Progress {
  int rank = 0, size = 1;
  std::size_t base = 0;   // already done before this call (counted in k)
  std::size_t total = 0;  // n
  std::size_t todo = 0;   // runs this rank starts now
  int finished = 0;
  Clock::time_point t0 = Clock::now();

  std::string line(const std::string& name, const RunOutcome& o) {
    ++finished;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta = el / finished * static_cast<double>(todo - static_cast<std::size_t>(finished));
    const std::string who = size > 1 ? fmt::format("rank {}: ", rank) : std::string();
    return fmt::format("{}[{}/{}] {} {}{} — {:.1f} s; ETA {:.0f} s", who, base + static_cast<std::size_t>(finished),
                       total, name, o.status, o.error.empty() ? "" : " (" + o.error + ")", o.wall_time_s, eta);
  }
};

// A rank bound by mpirun to fewer cores than the node has runs its simulations on those few only.
void note_binding(const FarmOptions& opt, int rank) {
  const int usable = usable_cores();
  const int node = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!opt.progress || usable >= node) return;
  opt.progress(fmt::format("rank {}: note: bound to {} of the node's {} cores; its runs share them "
                           "(mpirun --bind-to none lets them use the node)",
                           rank, usable, node));
}

// Runs this rank's share (indices into requests), at most opt.jobs at once.
void run_share(const std::vector<RunRequest>& requests, const std::vector<std::size_t>& share, const FarmOptions& opt,
               Progress& progress, std::vector<RunOutcome>& out) {
  const int jobs = std::max(1, opt.jobs);
  const int threads = threads_per_run(opt);
  ChildEnvironment env;
  std::vector<Active> active;
  std::size_t next = 0;
  while (next < share.size() || !active.empty()) {
    while (next < share.size() && static_cast<int>(active.size()) < jobs) {
      const std::size_t i = share[next++];
      const RunRequest& r = requests[i];
      // The points folder is the farm's own: what a killed earlier attempt left there (a folder made but not yet a
      // run folder, half a run) goes before the run starts again, so `granum run --force` never refuses it.
      std::error_code ec;
      fs::remove_all(run_dir(opt.output, r), ec);
      active.push_back({spawn_run(run_arguments(r, opt, threads), env.envp(), log_file(opt.output, r)), i, Clock::now()});
      if (opt.on_started) opt.on_started(i);
    }
    const Reaped w = wait_any(active);
    const Active a = active[w.slot];
    active.erase(active.begin() + static_cast<long>(w.slot));
    const RunRequest& r = requests[a.index];
    RunOutcome o = judge_run(opt, r, w);
    o.wall_time_s = std::chrono::duration<double>(Clock::now() - a.start).count();
    o.rank = progress.rank;
    write_record(record_file(opt.output, r), o);
    out[a.index] = o;
    if (opt.on_finished) opt.on_finished(a.index, out[a.index]);
    if (opt.progress) opt.progress(progress.line(r.name, out[a.index]));
  }
}

// After the last barrier: every run of every rank has its record on the shared disk.
void gather_records(const std::vector<RunRequest>& requests, const fs::path& output, std::vector<RunOutcome>& out) {
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (out[i].skipped) continue;
    if (read_record(record_file(output, requests[i]), out[i])) continue;
    out[i] = RunOutcome{};
    out[i].status = "failed";
    out[i].error = "no record of the run in " + record_file(output, requests[i]).string();
  }
}

}  // namespace

bool read_run_outcome(const fs::path& dir, RunOutcome& out) {
  const std::optional<run::RunRecord> rec = run::read_results_file(dir);
  if (!rec) return false;
  RunOutcome o;
  o.results = rec->results;
  o.wall_time_s = rec->wall_time_s;
  o.status = rec->failures.empty() ? "done" : "failed";
  if (!rec->failures.empty()) o.error = rec->failures.front();
  out = std::move(o);
  return true;
}

std::vector<RunOutcome> read_farm_outcomes(const std::vector<RunRequest>& requests, const fs::path& output) {
  std::vector<RunOutcome> out(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (read_record(record_file(output, requests[i]), out[i])) continue;
    if (!read_run_outcome(run_dir(output, requests[i]), out[i])) out[i] = RunOutcome{};
  }
  return out;
}

std::vector<RunOutcome> run_farm(const std::vector<RunRequest>& requests, const FarmOptions& opt) {
  check_requests(requests);
  fs::create_directories(opt.output / "points");
  Progress progress;
  progress.rank = mpi_rank();
  progress.size = mpi_size();
  std::vector<RunOutcome> out(requests.size());
  std::vector<std::size_t> share;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const bool mine = static_cast<int>(i % static_cast<std::size_t>(progress.size)) == progress.rank;
    progress.total += mine ? 1 : 0;
    if (opt.resume && already_done(opt, requests[i], out[i])) {
      out[i].skipped = true;
      progress.base += mine ? 1 : 0;
      continue;
    }
    out[i] = RunOutcome{};
    if (!mine) continue;
    share.push_back(i);
    // A record left by an earlier, killed or failed, attempt must not be read as this attempt's outcome.
    std::error_code ec;
    fs::remove(record_file(opt.output, requests[i]), ec);
  }
  progress.todo = share.size();
  // Every rank has judged the folder as it was before any run started, so all agree on what was already done.
  mpi_barrier();
  if (progress.size > 1) note_binding(opt, progress.rank);
  progress.t0 = Clock::now();
  run_share(requests, share, opt, progress, out);
  // Every rank's runs have finished and their records are on the shared folder.
  mpi_barrier();
  if (progress.size > 1) gather_records(requests, opt.output, out);
  return out;
}

}  // namespace granum::campaign
