// How a step's loops are shared among OpenMP threads: each thread takes one contiguous
// slice of the grains, the same slice in every per-grain stage of a step, so that the
// stages of one slice follow each other without a barrier and the result does not
// depend on the number of threads.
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
