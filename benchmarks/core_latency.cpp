// How far apart two cores are: a cache line bounced between two threads pinned to cores A and B (default 0 and 1),
// as round-trip time per exchange. On the 2-core development VM: 420-480 ns (docs/performance.md), i.e.
// the cores share no last-level cache, so data that changes core each step (a contact's outputs, a sphere's
// position) costs ~220 ns per cache line; cores that share one are ~50-100 ns apart. This is what decides how much a
// second thread can give, and why the engine lets each thread compute its own bodies' contacts.
//   core_latency [A B] [exchanges]    prints "round trip NNN ns" and a JSON line
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

bool pin(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

alignas(64) std::atomic<long> flag{0};

}  // namespace

int main(int argc, char** argv) {
  const int a = argc > 2 ? std::atoi(argv[1]) : 0, b = argc > 2 ? std::atoi(argv[2]) : 1;
  const long n = argc > 3 ? std::atol(argv[3]) : (argc == 2 ? std::atol(argv[1]) : 2000000);
  bool pinned = true;
  // the other thread answers each odd value with the next even one
  std::thread other([&] {
    pinned = pin(b) && pinned;
    for (long i = 0; i < n; ++i) {
      while (flag.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      flag.store(2 * i + 2, std::memory_order_release);
    }
  });
  pinned = pin(a) && pinned;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    flag.store(2 * i + 1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  other.join();
  const double ns = 1e9 * s / static_cast<double>(n);
  std::printf("core_latency cores %d and %d%s: round trip %.1f ns over %ld exchanges\n", a, b,
              pinned ? "" : " (pinning failed: the threads may share a core)", ns, n);
  std::printf("JSON {\"bench\":\"core_latency\",\"core_a\":%d,\"core_b\":%d,\"pinned\":%s,\"round_trip_ns\":%.1f}\n", a, b,
              pinned ? "true" : "false", ns);
  return 0;
}
