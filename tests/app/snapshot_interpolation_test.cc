// Frames between snapshots: grains on straight lines between their two places, matched
// by id whatever the arrays' order, the plate at the travel asked for, forces from the log.
#include "app/snapshot_interpolation.h"

#include <gtest/gtest.h>

namespace furrow {
namespace {

Snapshot Two(double x, double travel) {
  Snapshot s;
  s.plate_displacement = travel;
  s.time = travel / 0.1;
  s.has_plate = true;
  s.plate = MakePlatePose(1.0, 0.12 + travel, 0.12, 0.2, 0.002);
  s.id = {7, 9};
  s.x = {x, 0.3};
  s.y = {0.1, 0.1 + x};
  s.vx = {x, 0.0};
  s.vy = {0.0, 0.0};
  s.omega = {0.0, 0.0};
  s.radius = {0.005, 0.005};
  s.mass = {0.2, 0.2};
  s.dx = {x - 0.1, 0.0};
  s.dy = {0.0, x};
  return s;
}

TEST(InterpolateSnapshots, GrainsMoveOnStraightLinesMatchedById) {
  const Snapshot a = Two(0.10, 0.010);
  Snapshot b = Two(0.12, 0.011);
  // The engine re-sorted its grains between the two snapshots.
  std::swap(b.id[0], b.id[1]);
  std::swap(b.x[0], b.x[1]);
  std::swap(b.y[0], b.y[1]);
  std::swap(b.vx[0], b.vx[1]);
  std::swap(b.dx[0], b.dx[1]);
  std::swap(b.dy[0], b.dy[1]);
  const Snapshot s = InterpolateSnapshots(a, b, 0.0105);
  EXPECT_DOUBLE_EQ(s.plate_displacement, 0.0105);
  EXPECT_NEAR(s.time, 0.105, 1e-12);
  EXPECT_NEAR(s.x[0], 0.11, 1e-12);  // grain 7, halfway
  EXPECT_NEAR(s.vx[0], 0.11, 1e-12);
  EXPECT_NEAR(s.dx[0], 0.01, 1e-12);
  EXPECT_NEAR(s.x[1], 0.3, 1e-12);  // grain 9
  EXPECT_NEAR(s.y[1], 0.21, 1e-12);
  EXPECT_NEAR(s.plate.lower_x, 0.12 + 0.0105, 1e-12);
  EXPECT_NEAR(s.plate.upper_x - s.plate.lower_x, a.plate.upper_x - a.plate.lower_x, 1e-12);
  // At the ends, the snapshots themselves.
  EXPECT_DOUBLE_EQ(InterpolateSnapshots(a, b, 0.010).x[0], 0.10);
  EXPECT_DOUBLE_EQ(InterpolateSnapshots(a, b, 0.011).x[0], 0.12);
}

TEST(InterpolateSnapshots, ForcesComeFromTheLogAtTheTravel) {
  const Snapshot a = Two(0.1, 0.010), b = Two(0.1, 0.011);
  std::vector<ForceLogRow> rows;
  for (int k = -2; k <= 12; ++k) {
    ForceLogRow r;
    r.time = k * 0.01;
    r.plate_x = std::max(0.0, k * 0.001);
    r.drag = 10.0 * k;
    r.lift = 5.0 * k;
    rows.push_back(r);
  }
  const Snapshot s = InterpolateSnapshots(a, b, 0.0105, rows);
  EXPECT_DOUBLE_EQ(s.drag, 100.0);  // the row at 10 mm, the last at or before 10.5 mm
  EXPECT_DOUBLE_EQ(s.lift, 50.0);
}

}  // namespace
}  // namespace furrow
