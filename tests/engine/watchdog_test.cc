// The watchdog stops a run that has gone unstable, naming the step, the cause and the
// setting to change.
#include "engine/watchdog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"
#include "engine/time_step.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

// Steps until the watchdog speaks, at most max_steps.
void RunUntilUnstable(Simulation& sim, int max_steps) {
  for (int step = 0; step < max_steps && !sim.instability(); ++step) sim.Step();
}

TEST(Watchdog, TimeStepFarAboveTheStableRangeStopsTheRun) {
  Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  // 5 t_c, which scene validation would refuse: the plate-free bed's grain contacts
  // (t_c of the grain pair is sqrt(10) x the scene's) are integrated at omega dt ~ 2.5,
  // beyond Verlet's limit of 2, so every contact's energy grows each step.
  scene.time.dt = 5.0 * SceneCriticalTimeStep(scene);
  Simulation sim(CompileModel(scene), bed.grains);
  RunUntilUnstable(sim, 1000);
  ASSERT_TRUE(sim.instability());
  const Instability& why = *sim.instability();
  EXPECT_LE(why.step, 1000);
  const std::string message = why.Message();
  EXPECT_THAT(message, HasSubstr("unstable at step " + std::to_string(why.step)));
  // A cause with its numbers, then the advice naming dt and its ratio to t_c.
  EXPECT_THAT(why.cause, MatchesRegex(".*(overlap reached|energy appeared|non-finite|left the "
                                      "box).*"));
  EXPECT_THAT(message, HasSubstr("dt is 5 t_c"));
  EXPECT_THAT(message, HasSubstr("time.dt"));
}

TEST(Watchdog, NaNInAVelocityIsCaught) {
  const Scene scene = testing::SmallBedScene();
  Simulation sim(CompileModel(scene), PrepareBed(CompileModel(scene)).grains);
  for (int step = 0; step < 5; ++step) sim.Step();
  ASSERT_FALSE(sim.instability());
  // Index 0: the first non-finite grain the diagnostics report, whatever the NaN
  // reaches through its contacts before the check.
  sim.mutable_state().grains.vx[0] = std::numeric_limits<double>::quiet_NaN();
  const uint32_t id = sim.state().grains.id[0];
  RunUntilUnstable(sim, kCheckInterval);
  ASSERT_TRUE(sim.instability());
  // Step() is an Advance of one step, whose last step the watchdog looks at: the NaN is
  // caught at the very next step, not at the next multiple of kCheckInterval.
  EXPECT_EQ(sim.instability()->step, 6);
  EXPECT_THAT(sim.instability()->Message(),
              HasSubstr("grain " + std::to_string(id) + " has a non-finite position or velocity"));
}

// Whatever step an Advance ends at, the watchdog has looked at it: a run cannot end
// "complete" between two of its regular looks (every kCheckInterval steps).
TEST(Watchdog, TheLastStepOfEveryAdvanceIsChecked) {
  const Scene scene = testing::SmallBedScene();
  Simulation sim(CompileModel(scene), PrepareBed(CompileModel(scene)).grains);
  sim.Advance(kCheckInterval);  // the regular look at step 16
  ASSERT_FALSE(sim.instability());
  sim.mutable_state().grains.vx[0] = std::numeric_limits<double>::quiet_NaN();
  sim.Advance(5);  // steps 17 .. 21, no regular look among them
  ASSERT_TRUE(sim.instability());
  EXPECT_EQ(sim.instability()->step, kCheckInterval + 5);
  EXPECT_THAT(sim.instability()->cause, HasSubstr("non-finite"));
}

// The extra look only reads the state: chunks of any length give the same numbers.
TEST(Watchdog, LookingAtTheLastStepChangesNoNumber) {
  const Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  Simulation by_16(CompileModel(scene), bed.grains), by_7(CompileModel(scene), bed.grains);
  for (Simulation* sim : {&by_16, &by_7}) {
    sim->InsertPlate(bed.free_surface);
    sim->StartPlate();
  }
  for (int k = 0; k < 14; ++k) by_16.Advance(16);
  for (int k = 0; k < 32; ++k) by_7.Advance(7);
  ASSERT_EQ(by_16.state().step, by_7.state().step);
  ASSERT_FALSE(by_16.instability() || by_7.instability());
  EXPECT_EQ(by_16.state().grains.x, by_7.state().grains.x);
  EXPECT_EQ(by_16.state().grains.vy, by_7.state().grains.vy);
  EXPECT_EQ(by_16.drag(), by_7.drag());
}

TEST(Watchdog, StaysQuietOnAStableRun) {
  Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  Simulation sim(CompileModel(scene), bed.grains);
  sim.InsertPlate(bed.free_surface);
  sim.StartPlate();
  for (int step = 0; step < 2000; ++step) sim.Step();
  EXPECT_FALSE(sim.instability()) << sim.instability()->Message();
}

TEST(Watchdog, EnergyFromNowhereIsCaught) {
  const Scene scene = testing::SmallBedScene();
  Simulation sim(CompileModel(scene), PrepareBed(CompileModel(scene)).grains);
  for (int step = 0; step < 5; ++step) sim.Step();
  // Lift every grain by 3 mean radii at once: energy appears with no work put in,
  // ~3x the watchdog's energy scale (the weight lifted by one mean radius), against a
  // bound of 0.1x.
  Grains& g = sim.mutable_state().grains;
  for (double& y : g.y) y += 3.0 * scene.grains.mean_radius;
  RunUntilUnstable(sim, kCheckInterval);
  ASSERT_TRUE(sim.instability());
  EXPECT_THAT(sim.instability()->cause, HasSubstr("of energy appeared"));
}

}  // namespace
}  // namespace furrow
