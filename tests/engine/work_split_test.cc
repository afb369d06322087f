// The cut of a shared loop among threads (engine/work_split.h): the parts cover the items
// exactly, and the shares move to where the threads take equal times.
#include "engine/work_split.h"

#include <gtest/gtest.h>

#include <vector>

namespace furrow {
namespace {

// Each thread's seconds for its part when thread t takes cost[t] s per item.
std::vector<double> Times(const WorkSplit& split, int64_t n, const std::vector<double>& cost) {
  std::vector<double> seconds;
  for (int t = 0; t < split.threads(); ++t) {
    const Range r = split.Of(t, n);
    seconds.push_back(double(r.end - r.begin) * cost[size_t(t)]);
  }
  return seconds;
}

TEST(WorkSplit, PartsCoverTheItemsInOrderCutAtTheAlignment) {
  WorkSplit split;
  split.Size(3);
  std::vector<double> seconds = {1.0, 3.0, 2.0};  // moves the shares off a third each
  for (int pass = 0; pass < 20; ++pass) split.Update(seconds.data());
  for (int64_t n : {0, 5, 8, 1001, 10121}) {
    int64_t at = 0;
    for (int t = 0; t < 3; ++t) {
      const Range r = split.Of(t, n, 8);
      EXPECT_EQ(r.begin, at) << n;
      EXPECT_LE(r.begin, r.end);
      EXPECT_TRUE(r.end % 8 == 0 || r.end == n) << n;
      at = r.end;
    }
    EXPECT_EQ(at, n);
  }
}

TEST(WorkSplit, SharesMoveToEqualTimes) {
  // Thread 0 takes 1.5 times as long per item: equal times at shares 0.4 and 0.6.
  WorkSplit split;
  split.Size(2);
  EXPECT_DOUBLE_EQ(split.share(0), 0.5);
  const int64_t n = 1000000;
  for (int pass = 0; pass < 200; ++pass) split.Update(Times(split, n, {1.5e-9, 1e-9}).data());
  EXPECT_NEAR(split.share(0), 0.4, 1e-5);
  EXPECT_NEAR(split.share(1), 0.6, 1e-5);
}

TEST(WorkSplit, OneSlowPassMovesTheSharesByAtMostThePace) {
  WorkSplit split;
  split.Size(2);
  const double slow[] = {100e-6, 1e-6};  // an interrupt in thread 0's part
  split.Update(slow);
  // Equal times would give thread 0 about 1 % of the items; a tenth of the way there.
  EXPECT_NEAR(split.share(0), 0.5 - WorkSplit::kPace * (0.5 - 1.0 / 101.0), 1e-12);
}

TEST(WorkSplit, NoShareFallsBelowTheLeast) {
  WorkSplit split;
  split.Size(2);
  const double stalled[] = {1.0, 1e-6};  // thread 0 descheduled, pass after pass
  for (int pass = 0; pass < 200; ++pass) split.Update(stalled);
  EXPECT_DOUBLE_EQ(split.share(0), WorkSplit::kLeast / 2);
  EXPECT_DOUBLE_EQ(split.share(0) + split.share(1), 1.0);
  EXPECT_GT(split.Of(0, 1000).end, 0);
}

}  // namespace
}  // namespace furrow
