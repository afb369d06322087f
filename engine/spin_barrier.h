// How the threads of one parallel region wait for each other: by spinning, then by
// yielding. A step meets at one barrier; libgomp's `omp barrier` ends each with a futex
// wake-up, a system call whether anyone sleeps or not, and on these virtual machines that
// took more time than the work of a small step (measured: `furrow bench` on two threads).
// Yielding after a few tens of microseconds keeps a thread that waits for a descheduled
// one from taking its core for the rest of the time slice; the thread governor
// (engine/thread_governor.h) then moves the run to one thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace furrow {

inline constexpr int kSpins = 4096;  // pauses before the first yield (~10-50 us)

// One pause of a wait: the first kSpins spin, the later ones yield the core.
inline void Pause(int& spins) {
  if (spins < kSpins) {
    ++spins;
#if defined(__x86_64__)
    _mm_pause();
#endif
  } else {
    std::this_thread::yield();
  }
}

// Returns once `value` (a count that only grows) has reached `at_least`; what the thread that
// stored it wrote before is then visible.
inline void AwaitAtLeast(const std::atomic<int64_t>& value, int64_t at_least) {
  for (int spins = 0; value.load(std::memory_order_acquire) < at_least;) Pause(spins);
}

// A value on a cache line of its own, whole: what one thread writes often, apart from what the
// others read.
template <typename T>
struct alignas(64) OwnLine {
  T value{};
};

class SpinBarrier {
 public:
  explicit SpinBarrier(int threads = 1) : threads_(threads) {}
  // The team's size; only while no thread waits.
  void SetThreads(int threads) { threads_ = threads; }

  // Returns when all `threads` have called it; what each wrote before is visible to all.
  void Wait() {
    if (threads_ <= 1) return;
    const uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      return;
    }
    for (int spins = 0; generation_.load(std::memory_order_acquire) == generation;) Pause(spins);
  }

 private:
  int threads_;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<uint32_t> generation_{0};
};

}  // namespace furrow
