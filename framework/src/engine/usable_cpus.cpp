// How many CPUs this process may use: its affinity mask, and a cgroup v2 CPU quota where one is set (a container
// limited to 2 CPUs on a 64-core host must not start 64 threads). OMP_NUM_THREADS, when set, wins.
#include "granum/engine/usable_cpus.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

namespace granum {

int usable_cpus() {
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  int n = 0;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
  if (n <= 0) n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::ifstream q("/sys/fs/cgroup/cpu.max");  // "max 100000" or "200000 100000" (quota, period in us)
  std::string quota, period;
  if (q >> quota >> period && quota != "max") {
    const double cpus = std::stod(quota) / std::stod(period);
    if (cpus > 0) n = std::min(n, std::max(1, static_cast<int>(std::ceil(cpus))));
  }
  return n;
}

}  // namespace granum
