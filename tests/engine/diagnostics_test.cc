// How threads share a watchdog look (engine/diagnostics.h): every block falls to exactly one
// thread, the one whose grains or pairs it starts with.
#include "engine/diagnostics.h"

#include <gtest/gtest.h>

#include <vector>

namespace furrow {
namespace {

TEST(Diagnostics, EveryBlockOfALookFallsToTheThreadItStartsIn) {
  for (const int64_t n : {int64_t(1), int64_t(2048), int64_t(10121), int64_t(70000)}) {
    State state;
    state.grains.x.resize(size_t(n));
    const int64_t m = 3 * n + 5;
    state.pairs.i.resize(size_t(m));
    const int64_t blocks = DiagnoseBlockCount(state);
    // Three threads, cut anywhere (an empty part among them), grains and pairs apart.
    const std::vector<int64_t> grain_cuts = {0, n / 3, n / 3, n};
    const std::vector<int64_t> pair_cuts = {0, m / 2 + 7, m - 1, m};
    std::vector<int> taken(size_t(blocks), 0);
    for (size_t t = 0; t < 3; ++t) {
      const std::array<Range, 2> own = DiagnoseBlocksOf(state, {grain_cuts[t], grain_cuts[t + 1]},
                                                        {pair_cuts[t], pair_cuts[t + 1]});
      for (const Range r : own) {
        for (int64_t b = r.begin; b < r.end; ++b) {
          ASSERT_GE(b, 0);
          ASSERT_LT(b, blocks);
          ++taken[size_t(b)];
        }
      }
      // Its first grain block starts at one of its grains.
      if (own[0].begin < own[0].end) {
        EXPECT_GE(own[0].begin * 2048, grain_cuts[t]);
        EXPECT_LT(own[0].begin * 2048, grain_cuts[t + 1]);
      }
    }
    for (int64_t b = 0; b < blocks; ++b) EXPECT_EQ(taken[size_t(b)], 1) << n << " block " << b;
  }
}

}  // namespace
}  // namespace furrow
