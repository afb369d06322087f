// Bed preparation and the measures of a bed.
#include "engine/bed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/model.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

TEST(Bed, RandomIsSplitMix64) {
  // The reference sequence of SplitMix64 (Vigna) for seed 1234567.
  Random random(1234567);
  EXPECT_EQ(random.Next(), 6457827717110365317ull);
  EXPECT_EQ(random.Next(), 3203168211198807973ull);
  EXPECT_EQ(random.Next(), 9817491932198370423ull);
  Random unit(3);
  for (int k = 0; k < 1000; ++k) {
    const double u = unit.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Bed, GrainCountFillsTheDepthAtThePackingFraction) {
  Scene scene;
  // phi W D / (pi r^2 (1 + p^2 / 3)) = 0.84 * 0.6 * 0.2 / (pi 0.005^2 * 1.013333) = 1266.5
  EXPECT_EQ(CompileModel(scene).bed.grain_count, 1267);
}

TEST(Bed, MeasuresOfASquareLattice) {
  // Disks of r = 5 mm on a square lattice of pitch 2r, 60 columns x 20 rows filling
  // 0.6 m x 0.2 m: packing pi / 4, and the top of every column at 0.2 m. The bulk
  // window [0.05, 0.55) x [0.05, 0.15) holds exactly 50 x 10 centres.
  Snapshot s;
  const double r = 0.005;
  for (int row = 0; row < 20; ++row) {
    for (int col = 0; col < 60; ++col) {
      s.x.push_back(r + 2.0 * r * col);
      s.y.push_back(r + 2.0 * r * row);
      s.radius.push_back(r);
    }
  }
  const double surface = FreeSurfaceHeight(s, 0.6, r);
  EXPECT_NEAR(surface, 0.2, 1e-12);
  EXPECT_NEAR(BulkPackingFraction(s, 0.6, r, surface), std::numbers::pi / 4.0, 1e-12);
  // A bed too shallow for the window has no bulk.
  EXPECT_TRUE(std::isnan(BulkPackingFraction(s, 0.6, r, 0.09)));
}

TEST(Bed, PapersSceneSettlesToItsPackingAndDepth) {
  Scene scene;  // the paper's grains, box and bed
  scene.time.dt = 6.2e-5;
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  EXPECT_TRUE(bed.settled) << bed.note;
  RecordProperty("packing_fraction", testing::Sci(bed.packing_fraction));
  RecordProperty("free_surface", testing::Sci(bed.free_surface));
  RecordProperty("settle_time", testing::Sci(bed.settle_time));
  EXPECT_EQ(bed.grains.x.size(), size_t(CompileModel(scene).bed.grain_count));
  // 0.84 +- 0.01: the lead measured 0.838-0.845 over seeds 1-4 with settle_friction
  // 0.46; the spread between seeds is ~0.004, so 0.01 is 2.5 spreads.
  EXPECT_NEAR(bed.packing_fraction, 0.84, 0.01);
  // The grain count is chosen for the depth at phi = 0.84; the looser top layer and
  // the walls' boundary layers keep the surface within 1 cm (two diameters) of it.
  EXPECT_NEAR(bed.free_surface, scene.bed.depth, 0.01);
  // Settled means at rest: below the kinetic-energy bound per grain.
  double kinetic = 0.0;
  for (size_t k = 0; k < bed.grains.x.size(); ++k) {
    kinetic += 0.5 * bed.grains.mass[k] *
               (bed.grains.vx[k] * bed.grains.vx[k] + bed.grains.vy[k] * bed.grains.vy[k]);
  }
  EXPECT_LT(kinetic / bed.grains.x.size(), scene.bed.settle_kinetic_energy);
}

TEST(Bed, SameSeedSameBedOtherSeedOtherBed) {
  const Scene scene = testing::SmallBedScene();
  const PreparedBed a = PrepareBed(CompileModel(scene));
  const PreparedBed b = PrepareBed(CompileModel(scene));
  EXPECT_EQ(a.grains.x, b.grains.x);
  EXPECT_EQ(a.grains.y, b.grains.y);
  EXPECT_EQ(a.grains.vx, b.grains.vx);
  Scene other = scene;
  other.seed = 2;
  const PreparedBed c = PrepareBed(CompileModel(other));
  EXPECT_NE(a.grains.x, c.grains.x);
}

TEST(Bed, GrainCountUsesTheMeanSquaredRadius) {
  Scene scene;
  // Radii uniform in [a, b]: <r^2> = (a^2 + a b + b^2) / 3.
  const double a = 0.004;
  const double b = 0.006;
  const double mean_r2 = (a * a + a * b + b * b) / 3.0;
  const double expected = 0.84 * 0.6 * 0.2 / (std::numbers::pi * mean_r2);
  EXPECT_NEAR(EstimatedGrainCount(scene), expected, 1e-9 * expected);
  EXPECT_EQ(CompileModel(scene).bed.grain_count, std::llround(expected));  // 1267, the paper's bed
}

}  // namespace
}  // namespace furrow
