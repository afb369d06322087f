// How one of a step's shared loops is cut among the threads: each thread's share of the
// items, moved after every timed pass toward shares that take the threads equal times.
// Equal cuts left each thread waiting 6-8 us a step for the other at the step's barriers
// on a 10,117-grain bed (one thread's slice of the grains holds more pairs and boundary
// contacts; the master's part of the pair loop waits for the serial end of the step before), a
// sixth of a 100 us step; and on these virtual machines one core is at times slower than the
// other. No number depends on the cut: every item's result is its own (engine/parallel.h).
//
// Every thread keeps its own copy and updates it from the same times with the same arithmetic,
// so that all copies agree without a write to shared memory.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/parallel.h"

namespace furrow {

class WorkSplit {
 public:
  // A pass's times move the shares by this part of the way to equal times: one slow pass
  // (an interrupt, a page fault) moves them little.
  static constexpr double kPace = 0.1;
  // No thread's share falls below this part of an equal share.
  static constexpr double kLeast = 0.1;

  // Equal shares for `threads` threads, unless the split has so many already.
  void Size(int threads) {
    if (share_.size() != size_t(threads)) share_.assign(size_t(threads), 1.0 / threads);
  }
  int threads() const { return int(share_.size()); }
  double share(int thread) const { return share_[size_t(thread)]; }

  // Thread `thread`'s part of n items: contiguous, cut at multiples of `align` (the last part
  // ends at n), the parts in thread order covering all n.
  Range Of(int thread, int64_t n, int64_t align = 1) const {
    return {Cut(thread, n, align), Cut(thread + 1, n, align)};
  }

  // Each thread's seconds for its part of the last pass (one entry per thread).
  void Update(const double* seconds) {
    // Items per second of each thread, in shares: the shares that would have taken equal times.
    double speed_sum = 0.0;
    for (size_t t = 0; t < share_.size(); ++t) speed_sum += share_[t] / std::max(seconds[t], 1e-9);
    for (size_t t = 0; t < share_.size(); ++t) {
      const double even = share_[t] / std::max(seconds[t], 1e-9) / speed_sum;
      share_[t] = (1.0 - kPace) * share_[t] + kPace * even;  // still summing to 1
    }
    // The shares below the least raised to it, the others scaled down to make room.
    const double least = kLeast / double(share_.size());
    double raised = 0.0, rest = 0.0;
    for (double& s : share_) {
      if (s < least) {
        raised += least;
        s = least;
      } else {
        rest += s;
      }
    }
    if (raised == 0.0) return;
    for (double& s : share_) {
      if (s != least) s *= (1.0 - raised) / rest;
    }
  }

 private:
  int64_t Cut(int thread, int64_t n, int64_t align) const {
    if (thread >= int(share_.size())) return n;
    double before = 0.0;
    for (int t = 0; t < thread; ++t) before += share_[size_t(t)];
    const int64_t cut = int64_t(before * double(n) / double(align) + 0.5) * align;
    return std::min(cut, n);
  }

  std::vector<double> share_ = {1.0};
};

}  // namespace furrow
