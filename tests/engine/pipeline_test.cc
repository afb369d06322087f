// The run's pipeline as the hostile runs meet it (issue 8): a bed whose surface
// is not in the box stops the run before the plate goes in, and an instability is timed
// as the force log counts time.
#include "engine/pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

// A prepared bed of the small scene, settled once for the tests of this file.
const PreparedBed& SmallBed() {
  static const PreparedBed bed = PrepareBed(CompileModel(testing::SmallBedScene()));
  return bed;
}

BedSource Giving(PreparedBed bed) {
  return [bed](const Model&, const SettleProgress&) { return bed; };
}

// Issue 8: a pour that blew up leaves its surface above the box: the run stops there.
TEST(Pipeline, ABedWhoseSurfaceIsAboveTheBoxStopsTheRun) {
  const Model model = CompileModel(testing::SmallBedScene());
  PreparedBed bed = SmallBed();
  for (double& y : bed.grains.y) y += model.height;
  bed.free_surface += model.height;
  Pipeline pipeline(model, Giving(bed));
  const RunOutcome& outcome = pipeline.Run(Phase::kInsert);
  EXPECT_EQ(outcome.status, RunStatus::kUnstable);
  EXPECT_THAT(outcome.message, HasSubstr("free surface is at y = "));
  EXPECT_THAT(outcome.message, HasSubstr("above the container"));
  EXPECT_EQ(pipeline.Run().status, RunStatus::kUnstable) << "a stopped run stays stopped";
}

// A bed whose surface lies lower than the plate's immersion: the plate would reach
// through the floor.
TEST(Pipeline, ABedTooShallowForThePlateStopsTheRun) {
  const Model model = CompileModel(testing::SmallBedScene());
  PreparedBed bed = SmallBed();
  bed.free_surface = 0.5 * model.plate.shape.depth;
  Pipeline pipeline(model, Giving(bed));
  EXPECT_EQ(pipeline.Run(Phase::kInsert).status, RunStatus::kUnstable);
  EXPECT_THAT(pipeline.outcome().message, HasSubstr("below the floor"));
  PreparedBed nan_bed = SmallBed();
  nan_bed.free_surface = std::numeric_limits<double>::quiet_NaN();
  Pipeline nan_pipeline(model, Giving(nan_bed));
  EXPECT_NE(nan_pipeline.Run(Phase::kInsert).status, RunStatus::kComplete);
}

// Issue 11: the time of an instability is the force log's: from the plate's start while
// it moves, negative while it relaxes.
TEST(Pipeline, AnInstabilityIsTimedFromThePlatesStart) {
  Scene scene = testing::SmallBedScene();
  Model model = CompileModel(scene);
  // An overlap bound every contact of the bed passes at rest but not the plate's push.
  model.watchdog.max_overlap = 0.3;
  model.plate.kn = 0.05 * model.contact.kn;
  model.plate.ks = 0.05 * model.contact.ks;
  Pipeline pipeline(model, Giving(SmallBed()));
  const RunOutcome& outcome = pipeline.Run();
  ASSERT_EQ(outcome.status, RunStatus::kUnstable) << outcome.message;
  const Simulation& sim = pipeline.simulation();
  char when[64];
  if (sim.plate_time() >= 0.0) {
    std::snprintf(when, sizeof when, "(t = %.4g s, x = ", sim.plate_time());
  } else {
    const double relaxed = double(sim.state().step - outcome.of(Phase::kSeat).steps);
    std::snprintf(when, sizeof when, "(t = %.4g s, while the plate relaxes",
                  (relaxed - double(model.plan.relax_steps)) * model.dt);
  }
  EXPECT_THAT(outcome.message, HasSubstr(when));
  EXPECT_LT(sim.plate_time(), sim.state().time) << "not the time since the simulation began";
}

}  // namespace
}  // namespace furrow
