// The step barrier (engine/spin_barrier.h): nobody passes before everyone has arrived, and
// what each thread wrote before it is what the others read after it; also with more
// threads than cores (this machine has two), where the waiting threads yield.
#include "engine/spin_barrier.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

namespace furrow {
namespace {

// Each round every thread writes its slot (a plain store), waits, reads every slot, waits
// again. A thread that got past the first wait early would read a slot of the round
// before; one that got past the second early would overwrite a slot still being read.
int StaleReads(int threads, int rounds) {
  SpinBarrier barrier(threads);
  std::vector<int> slot(size_t(threads), -1);
  std::vector<int> stale(size_t(threads), 0);
  int team = 0;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();
    for (int r = 0; r < rounds; ++r) {
      slot[size_t(t)] = r;
      barrier.Wait();
      for (int u = 0; u < threads; ++u) stale[size_t(t)] += slot[size_t(u)] != r;
      barrier.Wait();
    }
  }
  EXPECT_EQ(team, threads) << "the runtime gave fewer threads than asked";
  int total = 0;
  for (int s : stale) total += s;
  return total;
}

TEST(SpinBarrier, NoThreadPassesBeforeAllArriveAndEveryWriteIsSeen) {
  EXPECT_EQ(StaleReads(2, 5000), 0);
  EXPECT_EQ(StaleReads(3, 500), 0);
  EXPECT_EQ(StaleReads(5, 100), 0);  // more threads than cores: the yield path
}

}  // namespace
}  // namespace furrow
