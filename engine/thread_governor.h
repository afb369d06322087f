// How many threads the next chunk of steps gets: the run's count, or one thread when that
// is faster. Threads that meet at two barriers a step wait for each other whenever another
// process takes one of their cores; then two threads run at a third to a half of one
// thread's speed (measured: `furrow bench --grains 1e4` beside a busy loop). The governor
// times the chunks and now and then runs a few chunks on the other count, switching when
// that was clearly faster: the first look after 4 chunks, then twice as long after every
// look that changed nothing (up to 128 chunks), so that looking costs little. A look whose
// first chunk is clearly slower ends there: beside a busy core a chunk on two threads takes
// two to three times as long, and four of them every 128 chunks cost a run 4-7 % (measured,
// README). The thread count changes no number (engine/parallel.h), only the wall time.
#pragma once

#include <cstdint>

namespace furrow {

class Simulation;

class ThreadGovernor {
 public:
  static constexpr int64_t kFirstLook = 4, kLongestWait = 128, kLookChunks = 4;
  // The other count's time per grain-step below this share of the usual: switch.
  static constexpr double kClearlyFaster = 0.9;
  // A look's first chunk above this share of the usual: the look ends, no switch.
  static constexpr double kClearlySlower = 1.25;

  // `threads`: the run's count (omp_get_max_threads() when 0).
  explicit ThreadGovernor(int threads = 0);

  // Advances `sim` by `steps` on the count chosen, timing it (Next, then Done).
  void Advance(Simulation& sim, int64_t steps);

  // Threads for the next chunk (sets OpenMP's count to it).
  int Next();
  // The chunk just run: `steps` steps of `grains` grains in `seconds`.
  void Done(int64_t steps, int64_t grains, double seconds);

  int threads() const { return threads_; }  // the run's count
  int chosen() const { return chosen_; }

 private:
  int threads_ = 1;
  int chosen_ = 1;  // the count the governor runs on
  int64_t chunks_ = 0, next_look_ = kFirstLook, wait_ = kFirstLook;
  int64_t looked_ = 0;  // chunks of the current look done (0: not looking)
  double usual_ = 0.0;  // s per grain-step on the chosen count, recent chunks
  double other_ = 0.0;  // s per grain-step of the look so far (sum)
};

}  // namespace furrow
