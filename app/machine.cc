#include "app/machine.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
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

}  // namespace furrow
