// The census of the inertial number around the plate (the paper's Fig. 8 numbers), on a
// field whose values are set by hand, so every share has an exact expected value.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/run_analysis.h"
#include "engine/plate_pose.h"

namespace furrow {
namespace {

TEST(InertialNumberCensusTest, SharesNearAndFarFromTheFieldAndThePlate) {
  const double d = 0.01, half = 0.002;
  CoarseFields f;
  f.grid = {.x0 = 0.0, .y0 = 0.0, .cell = 0.01, .nx = 60, .ny = 21};
  f.mean_diameter = d;
  f.computed = kFieldInertialNumber;
  f.inertial_number.assign(f.grid.size(), 1e-2);
  Snapshot s;
  s.has_plate = true;
  s.plate_displacement = 0.06;
  // A vertical plate at x = 0.3 from y = 0.1 up, out of the grid's top.
  s.plate = MakePlatePose(std::numbers::pi / 2, 0.3, 0.1, 0.2, half);
  // The gap to the plate's surface, from the geometry directly.
  auto gap = [&](double x, double y) {
    const double dy = y < 0.1 ? y - 0.1 : 0.0;
    return std::hypot(x - 0.3, dy) - half;
  };
  int cells = 0, far = 0, near = 0;
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i), y = f.grid.CellY(j);
      double& v = f.inertial_number[f.grid.Index(i, j)];
      if (j == f.grid.ny - 1) {  // above the bed: no material
        v = NAN;
        continue;
      }
      ++cells;
      if (gap(x, y) > 10.0 * d) {
        v = 1e-4;  // quasi-static far away
        ++far;
      }
      near += gap(x, y) < 2.0 * d && x > 0.3;
    }
  }
  const InertialNumberCensus c = CensusOfInertialNumber(f, s, 0.05);
  EXPECT_EQ(c.cells, cells);
  EXPECT_EQ(c.far_cells, far);
  EXPECT_EQ(c.near_cells, near);
  EXPECT_GT(near, 0);
  EXPECT_DOUBLE_EQ(c.below, double(far) / cells);
  EXPECT_DOUBLE_EQ(c.far_below, 1.0);
  EXPECT_DOUBLE_EQ(c.near_above, 1.0);
  EXPECT_DOUBLE_EQ(c.x, 0.06);
  EXPECT_DOUBLE_EQ(c.window, 0.05);
  // More than half the cells are far, so the median is the far value.
  ASSERT_GT(2 * far, cells);
  EXPECT_DOUBLE_EQ(c.median, 1e-4);

  // By distance: every band below 10 d flows, every one beyond is quasi-static, each band
  // holding the cells whose gap falls in it.
  ASSERT_FALSE(c.bands.empty());
  int banded = 0;
  for (const InertialNumberCensus::Band& b : c.bands) {
    int expected = 0;
    for (int j = 0; j < f.grid.ny - 1; ++j) {
      for (int i = 0; i < f.grid.nx; ++i) {
        const double g = gap(f.grid.CellX(i), f.grid.CellY(j)) / d;
        expected += g >= b.from_d && g < b.to_d;
      }
    }
    EXPECT_EQ(b.cells, expected) << b.from_d;
    banded += b.cells;
    EXPECT_DOUBLE_EQ(b.below, b.from_d >= 10.0 ? 1.0 : 0.0) << b.from_d;
    EXPECT_DOUBLE_EQ(b.median, b.from_d >= 10.0 ? 1e-4 : 1e-2) << b.from_d;
  }
  EXPECT_EQ(banded, cells);  // no cell lies inside the plate here
  EXPECT_DOUBLE_EQ(c.quasi_static_from_d, 10.0);

  // Half the near cells quasi-static: the near share halves.
  int flipped = 0;
  for (int j = 0; j < f.grid.ny - 1; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i), y = f.grid.CellY(j);
      if (gap(x, y) < 2.0 * d && x > 0.3 && (flipped++ % 2 == 0)) {
        f.inertial_number[f.grid.Index(i, j)] = 5e-4;
      }
    }
  }
  const InertialNumberCensus h = CensusOfInertialNumber(f, s, 0.05);
  EXPECT_DOUBLE_EQ(h.near_above, double(near - (near + 1) / 2) / near);
  EXPECT_DOUBLE_EQ(h.below, double(far + (near + 1) / 2) / cells);

  // A band between 20 and 30 d that flows again: the quasi-static bed begins beyond it.
  for (int j = 0; j < f.grid.ny - 1; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double g = gap(f.grid.CellX(i), f.grid.CellY(j)) / d;
      if (g >= 20.0 && g < 30.0) f.inertial_number[f.grid.Index(i, j)] = 2e-3;
    }
  }
  EXPECT_DOUBLE_EQ(CensusOfInertialNumber(f, s, 0.05).quasi_static_from_d, 30.0);
  // And nowhere quasi-static: no such distance.
  for (double& v : f.inertial_number) {
    if (std::isfinite(v)) v = 2e-3;
  }
  EXPECT_TRUE(std::isnan(CensusOfInertialNumber(f, s, 0.05).quasi_static_from_d));
}

}  // namespace
}  // namespace furrow
