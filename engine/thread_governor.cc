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
  if (threads_ > 1 && looked_ == 0 && chunks_ >= next_look_ && recent_count_ > 0) looked_ = 1;
  const int running = looked_ > 0 ? (chosen_ == 1 ? threads_ : 1) : chosen_;
  omp_set_num_threads(running);
  return running;
}

ThreadGovernor::Tally ThreadGovernor::Usual() const {
  Tally sum;
  for (int64_t k = 0; k < std::min<int64_t>(recent_count_, kUsualChunks); ++k) {
    sum.seconds += recent_[size_t(k)].seconds;
    sum.work += recent_[size_t(k)].work;
  }
  return sum;
}

void ThreadGovernor::Done(int64_t steps, int64_t grains, double seconds) {
  ++chunks_;
  if (threads_ == 1 || steps <= 0 || grains <= 0) return;
  const Tally chunk{seconds, double(steps) * double(grains)};
  if (looked_ == 0) {
    recent_[size_t(recent_count_++ % kUsualChunks)] = chunk;
    return;
  }
  look_.seconds += chunk.seconds;
  look_.work += chunk.work;
  const double usual = Usual().Rate();
  if (looked_ == 1 && chunk.Rate() < kManyTimesFaster * usual) return EndLook(true);
  if (look_.Rate() > kClearlySlower * usual) return EndLook(false);
  if (looked_ < kLookChunks || look_.seconds < kLookSeconds) {
    ++looked_;
    return;
  }
  EndLook(look_.Rate() < kClearlyFaster * usual);
}

// A switch starts the usual afresh from the look's chunks. The next look comes after 4
// chunks (a switch) or twice the last wait (none), and not before the run has done enough
// chunks for the time a look on the slower count loses to be at most kLookBudget of it.
void ThreadGovernor::EndLook(bool switch_count) {
  const double usual = Usual().Rate();
  const double chunk_work = look_.work / double(looked_);
  double faster = usual, lost = look_.seconds - usual * look_.work;
  if (switch_count) {
    faster = look_.Rate();
    lost = (usual - faster) * chunk_work;  // one chunk of a later look, on the old count
    chosen_ = chosen_ == 1 ? threads_ : 1;
    recent_[0] = look_;
    recent_count_ = 1;
  }
  const double affordable = lost / (kLookBudget * faster * chunk_work);
  wait_ = switch_count ? kFirstLook : std::min(2 * wait_, kLongestWait);
  if (affordable > double(wait_)) wait_ = int64_t(std::min(affordable, double(kLongestBudgetWait)));
  next_look_ = chunks_ + wait_;
  looked_ = 0;
  look_ = {};
}

}  // namespace furrow
