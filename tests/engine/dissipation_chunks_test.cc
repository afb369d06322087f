// A step's dissipation summed a chunk at a time (engine/dissipation_chunks.h): whichever
// chunks the threads sum, the total has the same bits as the serial end's alone.
#include "engine/dissipation_chunks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace furrow {
namespace {

bool SameBits(const StepDissipation& a, const StepDissipation& b) {
  return std::memcmp(&a, &b, sizeof(StepDissipation)) == 0;
}

TEST(DissipationChunks, WholeChunksAreThoseEveryItemOfWhichIsInTheRange) {
  // 40 items in chunks of 16: [0, 16), [16, 32), [32, 40).
  EXPECT_EQ(ChunkCount(40, 16), 3);
  EXPECT_EQ(ChunkCount(48, 16), 3);
  EXPECT_EQ(ChunkCount(0, 16), 0);
  const auto whole = [](int64_t begin, int64_t end) {
    const Range r = WholeChunks({begin, end}, 40, 16);
    return std::vector<int64_t>{r.begin, r.end};
  };
  EXPECT_EQ(whole(0, 40), (std::vector<int64_t>{0, 3}));   // all, the short last one too
  EXPECT_EQ(whole(0, 39), (std::vector<int64_t>{0, 2}));   // the last one lacks an item
  EXPECT_EQ(whole(5, 40), (std::vector<int64_t>{1, 3}));   // the first one lacks five
  EXPECT_EQ(whole(16, 32), (std::vector<int64_t>{1, 2}));  // exactly one
  EXPECT_EQ(whole(17, 31), (std::vector<int64_t>{2, 2}));  // none
  EXPECT_EQ(whole(40, 40), (std::vector<int64_t>{3, 3}));  // none, past the end
}

TEST(DissipationChunks, TheTotalIsTheSameWhoeverSumsWhichChunks) {
  // Values of many magnitudes, so that the order of the additions shows in the last bits.
  const int64_t count = 203, chunk = 16;
  std::vector<StepDissipation> items(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k) {
    const double v = std::pow(10.0, double(k % 11) - 5.0) * (1.0 + 0.1 * double(k % 7));
    items[size_t(k)] = {v, v / 3.0, v * 1.7};
  }
  const auto item = [&](int64_t k) { return items[size_t(k)]; };
  StepDissipation alone{1.0, 2.0, 3.0};
  AddInChunks(count, chunk, item, nullptr, {}, alone);
  // The same as chunk by chunk by hand.
  StepDissipation by_hand{1.0, 2.0, 3.0};
  for (int64_t first = 0; first < count; first += chunk) {
    StepDissipation c;
    for (int64_t k = first; k < std::min(count, first + chunk); ++k) {
      c.normal += items[size_t(k)].normal;
      c.tangential += items[size_t(k)].tangential;
      c.sliding += items[size_t(k)].sliding;
    }
    by_hand.normal += c.normal;
    by_hand.tangential += c.tangential;
    by_hand.sliding += c.sliding;
  }
  EXPECT_TRUE(SameBits(alone, by_hand));
  // Three threads' parts cut anywhere, an empty one among them: each sums its whole chunks.
  for (const std::vector<int64_t>& cuts : std::vector<std::vector<int64_t>>{
           {0, 70, 70, 203}, {0, 16, 150, 203}, {0, 1, 2, 203}, {0, 203, 203, 203}}) {
    std::vector<StepDissipation> sums(size_t(ChunkCount(count, chunk)),
                                      StepDissipation{NAN, NAN, NAN});
    std::vector<Range> done;
    for (size_t t = 0; t + 1 < cuts.size(); ++t) {
      done.push_back(WholeChunks({cuts[t], cuts[t + 1]}, count, chunk));
      SumChunks(done.back(), count, chunk, item, sums.data());
    }
    StepDissipation shared{1.0, 2.0, 3.0};
    AddInChunks(count, chunk, item, sums.data(), done, shared);
    EXPECT_TRUE(SameBits(alone, shared)) << cuts[1] << " " << cuts[2];
  }
}

}  // namespace
}  // namespace furrow
