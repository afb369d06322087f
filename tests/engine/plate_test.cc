// The plate: its placement, the removal of the grains it overlaps, and the direction
// of a frictionless plate's force.
#include "engine/plate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"
#include "engine/units.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

TEST(Plate, PlacementMeetsDepthHeightAndRearGap) {
  for (double degrees : {30.0, 60.0, 90.0, 120.0}) {
    SCOPED_TRACE(degrees);
    PlateSpec spec;
    spec.angle = Radians(degrees);
    const double surface = 0.2;
    const PlatePose p = PlacePlate(PlateShapeOf(spec), surface);
    EXPECT_NEAR(p.ux, std::cos(spec.angle), 1e-15);
    EXPECT_NEAR(p.uy, std::sin(spec.angle), 1e-15);
    EXPECT_NEAR(p.upper_x, p.lower_x + p.length * p.ux, 1e-15);
    EXPECT_NEAR(p.upper_y, p.lower_y + p.length * p.uy, 1e-15);
    EXPECT_LT(p.lower_y, p.upper_y);
    // The face's normal looks forward (+x), down for A < 90 deg.
    EXPECT_NEAR(p.normal_x(), std::sin(spec.angle), 1e-15);
    EXPECT_NEAR(p.normal_y(), -std::cos(spec.angle), 1e-15);
    // The capsule's lowest point is depth below the surface, its highest
    // height_above_surface above it, its rearmost rear_gap from the left wall.
    EXPECT_NEAR(p.lowest_y(), surface - spec.depth, 1e-12);
    EXPECT_NEAR(p.highest_y(), surface + spec.height_above_surface, 1e-12);
    EXPECT_NEAR(p.rear_x(), spec.rear_gap, 1e-12);
    // Moved, it keeps its shape.
    const PlatePose q = p.Shifted(0.05);
    EXPECT_NEAR(q.rear_x(), spec.rear_gap + 0.05, 1e-12);
    EXPECT_EQ(q.lower_y, p.lower_y);
  }
}

// The paper's plate: Z = 0.08 m, 0.10 m above the surface, 0.12 m from the left wall.
PlateShape PaperShape(double degrees) {
  PlateSpec spec;
  spec.angle = Radians(degrees);
  spec.thickness = 0.0;  // the centre line alone, for the hand values below
  return PlateShapeOf(spec);
}

TEST(Plate, VerticalPlateStandsAtTheRearGap) {
  const PlatePose p = PlacePlate(PaperShape(90), 0.2);
  EXPECT_NEAR(p.lower_x, 0.12, 1e-12);
  EXPECT_NEAR(p.upper_x, 0.12, 1e-12);
  EXPECT_NEAR(p.lower_y, 0.2 - 0.08, 1e-12);
  EXPECT_NEAR(p.upper_y, 0.2 + 0.10, 1e-12);
}

TEST(Plate, BelowNinetyDegreesTheTopLeadsAboveItTrails) {
  // At 45 degrees the horizontal run equals the vertical span 0.18 m.
  const PlatePose a = PlacePlate(PaperShape(45), 0.2);
  EXPECT_NEAR(a.lower_x, 0.12, 1e-12);
  EXPECT_NEAR(a.upper_x, 0.12 + 0.18, 1e-12);
  const PlatePose b = PlacePlate(PaperShape(135), 0.2);
  EXPECT_NEAR(b.upper_x, 0.12, 1e-12);
  EXPECT_NEAR(b.lower_x, 0.12 + 0.18, 1e-12);
  const PlatePose c = PlacePlate(PaperShape(60), 0.2);
  EXPECT_NEAR(c.length, 0.18 / std::sin(Radians(60)), 1e-12);
}

TEST(Plate, RemovingGrainsKeepsTheOthersHistory) {
  const Scene scene = testing::SmallBedScene();
  Simulation sim(CompileModel(scene), PrepareBed(CompileModel(scene)).grains);
  // A few steps at the run's friction so that springs are stretched.
  sim.SetFriction(scene.contact.friction);
  for (int step = 0; step < 50; ++step) sim.Step();
  State& s = sim.mutable_state();
  std::map<std::pair<uint32_t, uint32_t>, double> before;
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    before[{s.grains.id[s.pairs.i[p]], s.grains.id[s.pairs.j[p]]}] = s.pairs.xi[p];
  }
  std::vector<bool> remove(s.grains.size());
  for (size_t k = 0; k < remove.size(); k += 3) remove[k] = true;
  const size_t n = s.grains.size();
  RemoveGrains(s, remove);
  EXPECT_EQ(s.grains.size(), n - (n + 2) / 3);
  EXPECT_EQ(s.x_build.size(), s.grains.size());
  size_t stretched = 0;
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    ASSERT_LT(size_t(s.pairs.j[p]), s.grains.size());
    const uint32_t a = s.grains.id[s.pairs.i[p]], b = s.grains.id[s.pairs.j[p]];
    ASSERT_NE(a % 3, 0u);
    ASSERT_NE(b % 3, 0u);
    EXPECT_EQ(s.pairs.xi[p], before.at({a, b}));
    stretched += s.pairs.xi[p] != 0.0;
  }
  EXPECT_GT(stretched, 10u);
}

struct PlateRun {
  double mean_drag = 0.0, mean_lift = 0.0;
  double worst_step_ratio_error = 0.0;  // |drag / lift - tan A| / tan A over the steps
};

PlateRun DragPlate(const Scene& scene, const PreparedBed& bed) {
  Simulation sim(CompileModel(scene), bed.grains);
  sim.InsertPlate(bed.free_surface);
  for (int step = 0; step < scene.plate.relax_steps; ++step) sim.Step();
  sim.StartPlate();
  PlateRun run;
  const double tan_a = std::tan(scene.plate.angle);
  int steps = 0;
  while (sim.state().plate.displacement < scene.plate.travel) {
    sim.Step();
    run.mean_drag += sim.drag();
    run.mean_lift += sim.lift();
    if (std::abs(sim.lift()) > 1e-3) {
      run.worst_step_ratio_error =
          std::max(run.worst_step_ratio_error, std::abs(sim.drag() / sim.lift() / tan_a - 1.0));
    }
    ++steps;
  }
  EXPECT_FALSE(sim.instability()) << sim.instability()->Message();
  run.mean_drag /= steps;
  run.mean_lift /= steps;
  return run;
}

// One test for the three angles so that the bed is prepared once (each TEST is its
// own process under CTest).
TEST(Plate, FrictionlessPlatePushesAlongItsNormal) {
  Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  ASSERT_TRUE(bed.settled) << bed.note;
  for (double degrees : {30.0, 45.0, 60.0}) {
    SCOPED_TRACE(degrees);
    scene.plate.angle = degrees * kDegree;
    const PlateRun run = DragPlate(scene, bed);
    const double tan_a = std::tan(scene.plate.angle);
    // The plate resists: drag and lift both positive.
    EXPECT_GT(run.mean_drag, 0.0);
    EXPECT_GT(run.mean_lift, 0.0);
    // With mu = 0 every contact force on the plate lies along its face normal
    // (sin A, -cos A), so drag / lift = tan A at every step, not only on average: the
    // only error is the round-off of the sums (1e-9 is ~1e7 ulps).
    EXPECT_NEAR(run.mean_drag / run.mean_lift, tan_a, 1e-9 * tan_a);
    EXPECT_LT(run.worst_step_ratio_error, 1e-9);
    RecordProperty("drag_" + std::to_string(int(degrees)), testing::Sci(run.mean_drag));
    RecordProperty("worst_" + std::to_string(int(degrees)),
                   testing::Sci(run.worst_step_ratio_error));
  }
  // Control: a plate with friction is pushed off its normal; the same comparisons fail
  // by far more than their tolerance (1 % on the mean, per step much more).
  scene.plate.angle = 45.0 * kDegree;
  scene.plate.friction = 0.3;
  const PlateRun rough = DragPlate(scene, bed);
  EXPECT_GT(std::abs(rough.mean_drag / rough.mean_lift - 1.0), 0.01);
  EXPECT_GT(rough.worst_step_ratio_error, 0.05);
  RecordProperty("rough_ratio", testing::Sci(rough.mean_drag / rough.mean_lift));
}

}  // namespace
}  // namespace furrow
