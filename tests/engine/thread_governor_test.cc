// The thread governor (engine/thread_governor.h) on made-up chunk times: it keeps the run's
// count while that is faster, moves to one thread when a busy core makes one thread faster,
// and comes back when the core is free again.
#include "engine/thread_governor.h"

#include <gtest/gtest.h>
#include <omp.h>

namespace furrow {
namespace {

// One chunk of 100 steps of 1000 grains at `rate` s a grain-step; returns the threads it
// ran on.
int Chunk(ThreadGovernor& g, double rate) {
  const int threads = g.Next();
  EXPECT_EQ(omp_get_max_threads(), threads);
  g.Done(100, 1000, 1e5 * rate);
  return threads;
}

// Runs `chunks` chunks; a grain-step takes `one` s on one thread and `all` s on two.
// Returns how many chunks ran on one thread.
int Drive(ThreadGovernor& g, int chunks, double one, double all) {
  int on_one = 0;
  for (int c = 0; c < chunks; ++c) {
    // The count the next chunk runs on decides its rate: ask before running it.
    const int threads = g.Next();
    EXPECT_EQ(omp_get_max_threads(), threads);
    on_one += threads == 1;
    g.Done(100, 1000, 1e5 * (threads == 1 ? one : all));
  }
  return on_one;
}

TEST(ThreadGovernor, KeepsTheThreadsWhileTheyAreFaster) {
  ThreadGovernor g(2);
  const int on_one = Drive(g, 400, 30e-9, 18e-9);
  EXPECT_EQ(g.chosen(), 2);
  // Its looks at one thread: each ends after its first chunk, which is clearly slower (30
  // against 18 ns a grain-step), and loses 2/3 of a chunk, so that the next comes 66
  // chunks later (1 % of the time), then twice that up to 128: after 1, 67, 195 and 323.
  EXPECT_EQ(on_one, 4);
  omp_set_num_threads(1);
}

TEST(ThreadGovernor, MovesToOneThreadWhenTheOtherCoreIsBusyAndBack) {
  ThreadGovernor g(2);
  Drive(g, 40, 30e-9, 18e-9);  // a quiet machine
  EXPECT_EQ(g.chosen(), 2);
  // Another process takes a core: two threads at a third of one thread's speed.
  const int busy = 300;
  const int on_one = Drive(g, busy, 30e-9, 90e-9);
  EXPECT_EQ(g.chosen(), 1);
  EXPECT_GT(on_one, busy * 8 / 10) << "the governor should find one thread faster soon";
  // The core is free again: back to two threads at the next look.
  Drive(g, 200, 30e-9, 18e-9);
  EXPECT_EQ(g.chosen(), 2);
  omp_set_num_threads(1);
}

// Beside a busy core from the start, two threads' chunks can take many times one thread's:
// the first look, after the first chunk, switches at once, not after four chunks.
TEST(ThreadGovernor, StartingBesideABusyCoreItSwitchesAfterOneLookedChunk) {
  ThreadGovernor g(2);
  EXPECT_EQ(Chunk(g, 200e-9), 2);
  EXPECT_EQ(Chunk(g, 15e-9), 1);  // the look
  EXPECT_EQ(g.chosen(), 1);
  // A look at two threads would lose 12 chunks' time: the next one comes after 1 / 0.01
  // times that, about 1,233 chunks, and no later than 4,096.
  EXPECT_EQ(Drive(g, 1200, 15e-9, 200e-9), 1200);
  EXPECT_LT(Drive(g, ThreadGovernor::kLongestBudgetWait, 15e-9, 200e-9),
            ThreadGovernor::kLongestBudgetWait);
  EXPECT_EQ(g.chosen(), 1);
  omp_set_num_threads(1);
}

// A look's first chunk only a little faster does not switch alone: the look runs on.
TEST(ThreadGovernor, AFasterFirstChunkSwitchesOnlyWhenManyTimesFaster) {
  ThreadGovernor g(2);
  EXPECT_EQ(Chunk(g, 20e-9), 2);
  EXPECT_EQ(Chunk(g, 11e-9), 1);  // the look's first chunk, 0.55 of the usual: not yet
  EXPECT_EQ(g.chosen(), 2);
  EXPECT_EQ(g.Next(), 1);  // the look goes on
  omp_set_num_threads(1);
}

TEST(ThreadGovernor, OneThreadRunsStayOnOneThread) {
  ThreadGovernor g(1);
  EXPECT_EQ(Drive(g, 100, 30e-9, 18e-9), 100);
  omp_set_num_threads(1);
}

// Timing noise of 5 % does not make it switch: it asks for 10 %.
TEST(ThreadGovernor, SmallDifferencesDoNotSwitch) {
  ThreadGovernor g(2);
  Drive(g, 300, 30e-9, 28.5e-9);
  EXPECT_EQ(g.chosen(), 2);
  omp_set_num_threads(1);
}

}  // namespace
}  // namespace furrow
