// How loops are shared among OpenMP threads: each thread takes contiguous ranges of the
// items, and every item's result is its own (sums run over fixed blocks in a fixed order), so
// that the result depends neither on the number of threads nor on where the ranges are cut.
// A step's cuts follow the threads' times (engine/work_split.h, Simulation::Advance); the
// neighbour search cuts the grains evenly (ThreadSlice).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>

namespace furrow {

struct Range {
  int64_t begin = 0, end = 0;
};

// The calling thread's slice of n items (all of them outside a parallel region).
inline Range ThreadSlice(int64_t n) {
  const int64_t threads = omp_get_num_threads(), t = omp_get_thread_num();
  const int64_t chunk = (n + threads - 1) / threads;
  return {std::min(n, t * chunk), std::min(n, (t + 1) * chunk)};
}

}  // namespace furrow
