#include "engine/thread_governor.h"

#include <omp.h>

#include <algorithm>
#include <chrono>

#include "engine/simulation.h"

namespace furrow {

ThreadGovernor::ThreadGovernor(int threads)
    : threads_(threads > 0 ? threads : omp_get_max_threads()), chosen_(threads_) {}

void ThreadGovernor::Advance(Simulation& sim, int64_t steps) {
  Next();
  const auto start = std::chrono::steady_clock::now();
  sim.Advance(steps);
  Done(steps, int64_t(sim.state().grains.size()),
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

int ThreadGovernor::Next() {
  if (threads_ > 1 && looked_ == 0 && chunks_ >= next_look_ && usual_ > 0.0) looked_ = 1;
  const int running = looked_ > 0 ? (chosen_ == 1 ? threads_ : 1) : chosen_;
  omp_set_num_threads(running);
  return running;
}

void ThreadGovernor::Done(int64_t steps, int64_t grains, double seconds) {
  ++chunks_;
  if (threads_ == 1 || steps <= 0 || grains <= 0) return;
  const double rate = seconds / (double(steps) * double(grains));
  if (looked_ == 0) {
    usual_ = usual_ > 0.0 ? 0.75 * usual_ + 0.25 * rate : rate;
    return;
  }
  other_ += rate;
  const bool hopeless = looked_ == 1 && rate > kClearlySlower * usual_;
  if (!hopeless && looked_++ < kLookChunks) return;
  const bool switch_count = !hopeless && other_ / kLookChunks < kClearlyFaster * usual_;
  if (switch_count) {
    chosen_ = chosen_ == 1 ? threads_ : 1;
    usual_ = other_ / kLookChunks;
  }
  wait_ = switch_count ? kFirstLook : std::min(2 * wait_, kLongestWait);
  next_look_ = chunks_ + wait_;
  looked_ = 0;
  other_ = 0.0;
}

}  // namespace furrow
