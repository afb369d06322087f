#include "app/machine.h"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>

namespace furrow {

namespace {

// The first number in a file such as /sys/fs/cgroup/memory.max; 0 for "max" or none.
int64_t ReadLimit(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    return 0;
  }
  try {
    return std::stoll(text);
  } catch (...) {
    return 0;  // beyond int64: no limit worth the name
  }
}

}  // namespace

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int64_t AvailableMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  int64_t bytes = pages > 0 && page > 0 ? int64_t(pages) * int64_t(page) : 0;
  // cgroup v2, then v1.
  for (const char* path :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const int64_t limit = ReadLimit(path);
    if (limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;
  }
  return bytes;
}

int UsableThreads(int requested, int64_t grains) {
  const int64_t by_grains = std::max<int64_t>(1, grains / kGrainsPerThread);
  return int(std::clamp<int64_t>(requested, 1, std::min<int64_t>(AvailableCores(), by_grains)));
}

double CoreRoundTripNanoseconds() {
  // Each thread on a core of its own, the first two this process may use; the caller's
  // affinity is given back at the end.
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof allowed, &allowed) != 0 || CPU_COUNT(&allowed) < 2) return 0.0;
  int cores[2] = {-1, -1};
  for (int c = 0, found = 0; c < CPU_SETSIZE && found < 2; ++c) {
    if (CPU_ISSET(c, &allowed)) cores[found++] = c;
  }
  const auto pin = [](int core) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(core, &one);
    ::pthread_setaffinity_np(::pthread_self(), sizeof one, &one);
  };
  // At most 20,000 trips and 0.1 s: beside a busy core a trip can wait for a time slice.
  constexpr int kTrips = 20000;
  constexpr int kSpinsBetweenClockReads = 1 << 14;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now(), deadline = start + std::chrono::milliseconds(100);
  alignas(64) std::atomic<int> ball{0};  // odd: the other thread's to return
  alignas(64) std::atomic<bool> stop{false};
  // Spins until `ball` is `value`; false once the deadline or `stop` has come.
  const auto await = [&](int value) {
    for (int spins = 0; ball.load(std::memory_order_acquire) != value;) {
      if (++spins == kSpinsBetweenClockReads) {
        spins = 0;
        if (stop.load(std::memory_order_relaxed) || Clock::now() > deadline) return false;
      }
    }
    return true;
  };
  std::thread other([&] {
    pin(cores[1]);
    for (int k = 0; k < kTrips && await(2 * k + 1); ++k)
      ball.store(2 * k + 2, std::memory_order_release);
  });
  pin(cores[0]);
  // The first trips only bring both threads to their cores; the clock starts after them.
  constexpr int kWarmUp = 1000;
  int trips = 0;
  auto timed_from = start;
  for (; trips < kTrips; ++trips) {
    if (trips == kWarmUp) timed_from = Clock::now();
    ball.store(2 * trips + 1, std::memory_order_release);
    if (!await(2 * trips + 2)) break;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - timed_from).count();
  stop.store(true, std::memory_order_relaxed);
  other.join();
  ::pthread_setaffinity_np(::pthread_self(), sizeof allowed, &allowed);
  return trips > kWarmUp ? 1e9 * seconds / (trips - kWarmUp) : 0.0;
}

}  // namespace furrow
