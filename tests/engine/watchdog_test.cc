// The watchdog stops a run that has gone unstable, naming the step, the cause and the
// setting to change.
#include "engine/watchdog.h"

#ifdef _OPENMP
#include <omp.h>
#endif
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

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

// Issue 11: an overlap beyond watchdog.max_overlap with the energy balance intact is soft
// grains under load: recorded, and a stop only when the scene asks for one; past a whole
// radius it always stops. The diagnostics are the bed's own with the overlap set.
TEST(Watchdog, AnOverlapBeyondTheBoundUnderLoadIsRecordedAndStopsOnlyWhenAsked) {
  const Scene scene = testing::SmallBedScene();
  Model model = CompileModel(scene);
  Simulation sim(model, PrepareBed(model).grains);
  for (int step = 0; step < 5; ++step) sim.Step();
  sim.mutable_state().plate.displacement = 0.0123;  // where the peak is said to be
  Diagnostics d = sim.Diagnose();
  ASSERT_LT(d.max_overlap_ratio, model.watchdog.max_overlap);

  Watchdog warn(model);  // the default: watchdog.on_overlap = "warn"
  warn.Arm(sim.state(), d);
  d.max_overlap_ratio = 0.7;
  EXPECT_FALSE(warn.Check(sim.state(), d)) << "0.7 > 0.5 with the energy balance intact";
  d.max_overlap_ratio = 0.6;
  EXPECT_FALSE(warn.Check(sim.state(), d));
  EXPECT_EQ(warn.peak().ratio, 0.7);  // the largest, not the last
  EXPECT_EQ(warn.peak().step, sim.state().step);
  EXPECT_EQ(warn.peak().plate_x, 0.0123);
  d.max_overlap_ratio = 1.2;  // a centre inside another grain
  const std::optional<Instability> through = warn.Check(sim.state(), d);
  ASSERT_TRUE(through);
  EXPECT_THAT(through->cause, HasSubstr("1.2 of a grain radius"));
  EXPECT_THAT(through->advice, HasSubstr("contact.stiffness"));

  model.watchdog.overlap_stops = true;  // watchdog.on_overlap = "stop"
  Watchdog stop(model);
  d.max_overlap_ratio = sim.Diagnose().max_overlap_ratio;
  stop.Arm(sim.state(), d);
  d.max_overlap_ratio = 0.7;
  const std::optional<Instability> stopped = stop.Check(sim.state(), d);
  ASSERT_TRUE(stopped);
  EXPECT_THAT(stopped->cause, HasSubstr("watchdog.max_overlap = 0.5"));
  EXPECT_THAT(stopped->advice, HasSubstr("raise contact.stiffness"));
}

// A grain more than two radii past a side wall or the floor, or above twice the bed's top,
// has left the box. The diagnostics say where the grains reach (the watchdog has no pass of
// its own over them): exactly, by the first grain that reaches furthest.
TEST(Watchdog, AGrainOutOfTheBoxIsCaughtByWhereTheDiagnosticsSayTheGrainsReach) {
  const Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  Simulation sim(model, PrepareBed(model).grains);
  sim.Step();
  Watchdog watchdog(model);
  watchdog.Arm(sim.state(), sim.Diagnose());
  Grains& g = sim.mutable_state().grains;
  const double top = *std::max_element(g.y.begin(), g.y.end());
  const size_t k = 7, other = 11;
  const double r = g.radius[k], x = g.x[k], y = g.y[k];

  g.x[k] = model.width + 1.5 * r;  // past the right wall, not by two radii
  Diagnostics d = sim.Diagnose();
  EXPECT_LT(d.past_walls, 0.0);
  EXPECT_FALSE(watchdog.Check(sim.state(), d));

  g.x[k] = -3.0 * r;  // a radius further than two past the left wall
  d = sim.Diagnose();
  EXPECT_DOUBLE_EQ(d.past_walls, r);
  EXPECT_EQ(d.past_walls_grain, int32_t(k));
  std::optional<Instability> why = watchdog.Check(sim.state(), d);
  ASSERT_TRUE(why);
  EXPECT_THAT(why->cause, HasSubstr("grain " + std::to_string(g.id[k]) + " left the box at ("));

  g.x[k] = x;
  g.y[k] = -2.0 * r - 0.25 * r;                                 // below the floor
  g.y[other] = -2.0 * g.radius[other] - 0.5 * g.radius[other];  // further below
  d = sim.Diagnose();
  EXPECT_DOUBLE_EQ(d.past_walls, 0.5 * g.radius[other]);
  EXPECT_EQ(d.past_walls_grain, int32_t(other));

  g.y[k] = y;
  g.y[other] = 2.5 * std::max(top, model.height);  // above the limit, twice the bed's top
  d = sim.Diagnose();
  EXPECT_EQ(d.highest, g.y[other]);
  EXPECT_EQ(d.highest_grain, int32_t(other));
  why = watchdog.Check(sim.state(), d);
  ASSERT_TRUE(why);
  EXPECT_THAT(why->cause, HasSubstr("grain " + std::to_string(g.id[other]) + " left the box"));
}

#ifdef _OPENMP
// A look inside an Advance, where the threads share its blocks out and the master gives the
// verdict: every thread count stops the run at the same look, with the same diagnosis.
TEST(Watchdog, EveryThreadCountStopsAtTheSameLook) {
  const Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  std::vector<std::string> causes;
  std::vector<int64_t> steps;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim(CompileModel(scene), bed.grains, bed.history);
    sim.Advance(20);
    ASSERT_FALSE(sim.instability());
    sim.mutable_state().grains.y[3] = 3.0 * scene.container.height;  // out of the box
    sim.Advance(100);
    ASSERT_TRUE(sim.instability()) << threads;
    EXPECT_EQ(sim.instability()->step, 2 * kCheckInterval) << threads;  // the next look
    EXPECT_EQ(sim.state().step, 2 * kCheckInterval) << threads;         // the run stopped there
    causes.push_back(sim.instability()->cause);
  }
  omp_set_num_threads(1);
  EXPECT_THAT(causes[0], HasSubstr("left the box"));
  EXPECT_EQ(causes[0], causes[1]);
}
#endif

}  // namespace
}  // namespace furrow
