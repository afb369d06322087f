// Beds for the bench's scaling table (app/bench_bed.h): copies of a settled bed side by
// side keep every grain, spring and id of the bed they copy, minus the springs of the
// walls that the copies replace.
#include "app/bench_bed.h"

#include <gtest/gtest.h>

#include <set>

#include "engine/boundary.h"
#include "engine/neighbor_list.h"

namespace furrow {
namespace {

PreparedBed SmallBed() {
  PreparedBed bed;
  Snapshot& s = bed.grains;
  s.container_width = 0.1;
  // Three grains: one on the left wall, one in the middle, one on the right wall.
  s.id = {4, 0, 9};
  s.x = {0.005, 0.05, 0.095};
  s.y = {0.005, 0.02, 0.005};
  s.radius = {0.005, 0.005, 0.005};
  for (auto* v : {&s.vx, &s.vy, &s.omega, &s.dx, &s.dy}) v->assign(3, 0.0);
  s.vx[1] = 0.25;
  s.mass.assign(3, 0.2);
  bed.history = {{4, BoundaryKeyId(kWallLeft), 1e-6},
                 {9, BoundaryKeyId(kWallRight), 2e-6},
                 {4, BoundaryKeyId(kWallBottom), 3e-6},
                 {0, 4, 4e-6}};
  bed.settled = true;
  bed.free_surface = 0.03;
  return bed;
}

TEST(TileBed, CopiesSideBySideWithTheirSpringsAndDistinctIds) {
  const PreparedBed tile = SmallBed();
  const PreparedBed bed = TileBed(tile, 0.1, 3);
  const Snapshot& s = bed.grains;
  ASSERT_EQ(s.x.size(), 9u);
  EXPECT_DOUBLE_EQ(s.container_width, 0.3);
  std::set<uint32_t> ids(s.id.begin(), s.id.end());
  EXPECT_EQ(ids.size(), 9u);
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(s.x[3 * c + k], tile.grains.x[k] + 0.1 * c);
      EXPECT_EQ(s.y[3 * c + k], tile.grains.y[k]);
      EXPECT_EQ(s.vx[3 * c + k], tile.grains.vx[k]);
      EXPECT_EQ(s.id[3 * c + k], tile.grains.id[k] + 10u * c);  // ids 0..9 a copy
    }
  }
  // Per copy: the floor spring and the grain pair's; the left wall's in the first copy
  // only, the right wall's in the last only.
  int left = 0, right = 0, bottom = 0, pairs = 0;
  for (const ContactHistory& h : bed.history) {
    left += h.b == BoundaryKeyId(kWallLeft);
    right += h.b == BoundaryKeyId(kWallRight);
    bottom += h.b == BoundaryKeyId(kWallBottom);
    if (!IsBoundaryKeyId(h.b)) {
      ++pairs;
      EXPECT_EQ(h.a / 10, h.b / 10) << "a spring between grains of one copy";
      EXPECT_EQ(h.xi, 4e-6);
    }
  }
  EXPECT_EQ(left, 1);
  EXPECT_EQ(right, 1);
  EXPECT_EQ(bottom, 3);
  EXPECT_EQ(pairs, 3);
  for (const ContactHistory& h : bed.history) {
    if (h.b == BoundaryKeyId(kWallLeft)) {
      EXPECT_EQ(h.a, 4u);  // the first copy's
    }
    if (h.b == BoundaryKeyId(kWallRight)) {
      EXPECT_EQ(h.a, 9u + 20u);  // the last copy's
    }
  }
}

TEST(TileBed, OneCopyIsTheBedItself) {
  const PreparedBed tile = SmallBed();
  const PreparedBed bed = TileBed(tile, 0.1, 1);
  EXPECT_EQ(bed.grains.x, tile.grains.x);
  EXPECT_EQ(bed.grains.id, tile.grains.id);
  EXPECT_EQ(bed.history.size(), tile.history.size());
}

}  // namespace
}  // namespace furrow
