// The machine's facts the app reads: its cores and how far apart they are.
#include "app/machine.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace furrow {
namespace {

TEST(Machine, UsableThreadsAreAtMostTheCoresAndOneAFewHundredGrains) {
  const int cores = AvailableCores();
  ASSERT_GE(cores, 1);
  EXPECT_EQ(UsableThreads(1, 1000000), 1);
  EXPECT_EQ(UsableThreads(1000, 1000000), cores);
  EXPECT_EQ(UsableThreads(cores, kGrainsPerThread - 1), 1);
}

// The round trip is a mean over many trips, and it comes back even when every core is busy
// (a trip may then wait for a time slice): within its 0.1 s, here with a second of slack.
TEST(Machine, TheCoresRoundTripReturnsSoonEvenBesideBusyCores) {
  const double quiet = CoreRoundTripNanoseconds();
  if (AvailableCores() < 2) {
    EXPECT_EQ(quiet, 0.0);
    return;
  }
  EXPECT_GT(quiet, 0.0);
  EXPECT_TRUE(std::isfinite(quiet));
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (int k = 0; k < AvailableCores(); ++k) {
    busy.emplace_back([&stop] {
      while (!stop.load(std::memory_order_relaxed)) {
      }
    });
  }
  const auto start = std::chrono::steady_clock::now();
  const double crowded = CoreRoundTripNanoseconds();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stop.store(true);
  for (std::thread& t : busy) t.join();
  EXPECT_GE(crowded, 0.0);
  EXPECT_LT(seconds, 1.1);
}

}  // namespace
}  // namespace furrow
