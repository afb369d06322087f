// A step's dissipation summed a chunk at a time: kWallChunk boundary entries, or
// kBlockChunk pair blocks, each chunk's own sum first, then the chunks' sums in order into the
// ledger. A thread sums the chunks that lie wholly in its part of the step at the end of its
// step, while their values are in its cache; the serial end of the step takes those sums and
// sums the other chunks itself. A chunk's arithmetic is the same whoever sums it, so the
// ledger is the same whatever the thread count and the cuts.
//
// Why: the serial end had read every contact's dissipation, some hundred cache lines a step
// of the other thread's at 1e4 grains, and each of that thread's next writes to them took
// its line back. While the host put the two cores far apart (a round trip of 400 ns), that
// thread's boundary contacts took 2.8 times the share of its time they take while the cores
// are close (`perf record`, 2026-12-24), and the serial end 0.9 us a step (0.3 us now).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include "engine/contact_law.h"
#include "engine/parallel.h"

namespace furrow {

inline constexpr int64_t kWallChunk = 16;  // boundary entries a chunk
inline constexpr int64_t kBlockChunk = 8;  // pair blocks a chunk

inline int64_t ChunkCount(int64_t items, int64_t chunk) { return (items + chunk - 1) / chunk; }

// The chunks whose items all lie in `items` (of `count` items, `chunk` a chunk; the last
// chunk may be short).
inline Range WholeChunks(Range items, int64_t count, int64_t chunk) {
  const int64_t first = (items.begin + chunk - 1) / chunk;
  const int64_t end = items.end >= count ? ChunkCount(count, chunk) : items.end / chunk;
  return {first, std::max(first, end)};
}

// Chunk q's sum, item by item in order; item(k) is item k's StepDissipation.
template <typename Item>
StepDissipation ChunkSum(int64_t q, int64_t count, int64_t chunk, const Item& item) {
  StepDissipation sum;
  for (int64_t k = q * chunk, end = std::min(count, k + chunk); k < end; ++k) {
    const StepDissipation d = item(k);
    sum.normal += d.normal;
    sum.tangential += d.tangential;
    sum.sliding += d.sliding;
  }
  return sum;
}

// A thread's part: the sums of `chunks`, into sums[q].
template <typename Item>
void SumChunks(Range chunks, int64_t count, int64_t chunk, const Item& item,
               StepDissipation* sums) {
  for (int64_t q = chunks.begin; q < chunks.end; ++q) sums[q] = ChunkSum(q, count, chunk, item);
}

// The serial end: every chunk's sum in order added to `total`, from `sums` for the chunks in
// `done` (ranges in increasing order, some empty), the others summed here.
template <typename Item>
void AddInChunks(int64_t count, int64_t chunk, const Item& item, const StepDissipation* sums,
                 std::span<const Range> done, StepDissipation& total) {
  size_t r = 0;
  for (int64_t q = 0, chunks = ChunkCount(count, chunk); q < chunks; ++q) {
    while (r < done.size() && done[r].end <= q) ++r;
    const bool summed = r < done.size() && done[r].begin <= q;
    const StepDissipation c = summed ? sums[q] : ChunkSum(q, count, chunk, item);
    total.normal += c.normal;
    total.tangential += c.tangential;
    total.sliding += c.sliding;
  }
}

}  // namespace furrow
