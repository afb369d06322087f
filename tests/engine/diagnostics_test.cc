// A watchdog look (engine/diagnostics.h): its pair sums against each pair's own terms, and how
// threads share it: every block falls to exactly one thread, the one whose grains or pairs it
// starts with.
#include "engine/diagnostics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace furrow {
namespace {

// Pairs of every kind: touching and apart (a chain of random grains, about half its pairs
// touching, radii up to 2x apart), one exactly at contact (apart: no overlap), and, last, two
// whose ratios of overlap to radius are 1 and the next double above it (the look must not
// skip the second). Each pair's terms are taken here one by one, as the contact law defines
// them: the look's sums must be theirs (to rounding: a fused product may differ), its count
// and its largest ratio exact.
TEST(Diagnostics, PairSumsAreThoseOfEveryTouchingPair) {
  Model model;
  model.contact.kn = 1e5;
  model.contact.ks = 4e4;
  model.width = 10.0;
  State state;
  Grains& g = state.grains;
  PairList& pairs = state.pairs;
  const auto add_grain = [&](double x, double y, double r) {
    g.id.push_back(uint32_t(g.x.size()));
    g.x.push_back(x);
    g.y.push_back(y);
    g.radius.push_back(r);
    for (auto* v : {&g.vx, &g.vy, &g.omega}) v->push_back(0.0);
    g.inv_mass.push_back(1.0);
    g.inv_inertia.push_back(1.0);
  };
  const auto add_pair = [&](int a, int b, double xi) {
    pairs.i.push_back(a);
    pairs.j.push_back(b);
    pairs.xi.push_back(xi);
  };
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    const double r = 0.001 * (1.0 + unit(random));
    add_grain(k == 0 ? 0.01 : g.x.back() + g.radius.back() + r + 0.0004 * (unit(random) - 0.6),
              0.01 + 0.0001 * unit(random), r);
    if (k > 0) add_pair(k - 1, k, 1e-5 * (unit(random) - 0.5));
  }
  // Dyadic places and radii, so that every difference below is exact.
  const double r = 0x1p-10;
  add_grain(0.0, 1.0, r);  // exactly at contact
  add_grain(0x1p-9, 1.0, r);
  add_pair(n, n + 1, 1e-6);
  add_grain(0.0, 2.0, r);  // overlap r: ratio 1
  add_grain(0x1p-10, 2.0, r);
  add_pair(n + 2, n + 3, 2e-6);
  add_grain(0.0, 3.0, r);  // overlap r (1 + 2^-52): ratio 1 + 2^-52
  add_grain(0x1p-10 - 0x1p-62, 3.0, r);
  add_pair(n + 4, n + 5, 3e-6);
  double normal = 0.0, tangential = 0.0, largest = 0.0;
  int64_t contacts = 0;
  for (size_t p = 0; p < pairs.i.size(); ++p) {
    const int a = pairs.i[p], b = pairs.j[p];
    const double dist = std::sqrt(std::pow(g.x[b] - g.x[a], 2) + std::pow(g.y[b] - g.y[a], 2));
    const double overlap = g.radius[a] + g.radius[b] - dist;
    if (p + 3 == pairs.i.size()) {
      EXPECT_EQ(overlap, 0.0);
    }
    if (overlap <= 0.0) continue;
    ++contacts;
    normal += 0.5 * model.contact.kn * overlap * overlap;
    tangential += 0.5 * model.contact.ks * pairs.xi[p] * pairs.xi[p];
    largest = std::max(largest, overlap / std::min(g.radius[a], g.radius[b]));
  }
  ASSERT_GT(contacts, n / 4);
  ASSERT_LT(contacts, 3 * n / 4);
  ASSERT_EQ(largest, 1.0 + 0x1p-52);
  const Diagnostics d = Diagnose(model, state);
  EXPECT_EQ(d.contacts, contacts);
  EXPECT_NEAR(d.elastic_normal, normal, 1e-12 * normal);
  EXPECT_NEAR(d.elastic_tangential, tangential, 1e-12 * tangential);
  EXPECT_EQ(d.max_overlap_ratio, largest);
}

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
