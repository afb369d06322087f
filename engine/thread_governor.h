// How many threads the next chunk of steps gets: the run's count, or one thread when that
// is faster. Threads that meet every step wait for each other whenever another
// process takes one of their cores; then two threads run at a third to a half of one
// thread's speed (measured: `furrow bench --grains 1e4` beside a busy loop). The governor
// times the chunks and now and then runs a few chunks on the other count, switching when
// that was clearly faster: the first look after the run's first chunk, then 4 chunks after a
// switch, and twice as long after every look that changed nothing (up to 128 chunks); but
// never sooner than a look's lost time allows within 1 % of the run. Beside a busy core a
// chunk on two threads has taken 13-25 times one thread's time (the scheduler had put both
// threads on one core), and one such chunk every 128 costs a run 10-20 %; with the budget
// the next look comes some 1,000-2,000 chunks later (3-5 s on a 10,000-grain bed), which is
// how long a run takes to notice that the other core is free again.
//
// Both sides of the comparison are means over several chunks, weighted by their grain-steps:
// beside a busy core, 16-step chunks on two threads take 0.6x or 2-4x one thread's time by
// turns (the scheduler gives the second thread a core or not), and a chunk with a list
// rebuild takes 1.4x the others; with one chunk as the usual, or a mean that one chunk moves
// by a quarter, and looks of four chunks (10 ms), the governor switched back and forth. A look
// runs at least 4 chunks and 50 ms, but ends as soon as its mean is clearly slower, and
// switches after its first chunk if that was many times faster (a run that starts on two
// threads beside a busy core). Measured on a 10,117-grain bed beside `yes`, whole runs of
// 1,134 chunks: two threads 0.99 of one thread (medians of six), 0.92 before. The thread
// count changes no number (engine/parallel.h), only the wall time.
#pragma once

#include <array>
#include <cstdint>

namespace furrow {

class Simulation;

class ThreadGovernor {
 public:
  static constexpr int64_t kStartLook = 1, kFirstLook = 4, kLongestWait = 128, kLookChunks = 4;
  // A look that is not clearly slower runs at least kLookChunks and this long (s).
  static constexpr double kLookSeconds = 0.05;
  // The usual: the mean of this many recent chunks on the chosen count.
  static constexpr int kUsualChunks = 16;
  // The look's mean below this share of the usual after its chunks: switch.
  static constexpr double kClearlyFaster = 0.9;
  // A look's first chunk below this share of the usual: switch at once.
  static constexpr double kManyTimesFaster = 0.5;
  // A look's mean so far above this share of the usual: the look ends, no switch.
  static constexpr double kClearlySlower = 1.25;
  // The share of a run's time that looks on the slower count may lose, and the longest
  // wait that this makes (chunks).
  static constexpr double kLookBudget = 0.01;
  static constexpr int64_t kLongestBudgetWait = 4096;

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
  // Seconds and grain-steps of some chunks; `Rate` is their mean s per grain-step.
  struct Tally {
    double seconds = 0.0, work = 0.0;
    double Rate() const { return seconds / work; }
  };
  Tally Usual() const;
  void EndLook(bool switch_count);

  int threads_ = 1;
  int chosen_ = 1;  // the count the governor runs on
  int64_t chunks_ = 0, next_look_ = kStartLook, wait_ = kFirstLook;
  int64_t looked_ = 0;                        // chunks of the current look done (0: not looking)
  std::array<Tally, kUsualChunks> recent_{};  // the chosen count's last chunks, a ring
  int64_t recent_count_ = 0;                  // chunks put in the ring since it was cleared
  Tally look_;                                // the current look's chunks
};

}  // namespace furrow
