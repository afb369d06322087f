// When frames fall due: per mm, per second, and the lesson's playback spans (slow motion),
// for a live run (Clock) and a replay (Travels).
#include "app/frame_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow {
namespace {

RenderModel PerMm(double frames_per_mm) {
  RenderModel r;
  r.frames_per_mm = frames_per_mm;
  r.frames_per_second = 30.0;
  return r;
}

TEST(FrameSchedule, WithoutSpansTheClockIsPerMmOrPerSecond) {
  const FrameSchedule per_mm(PerMm(2.0), 0.1);
  EXPECT_DOUBLE_EQ(per_mm.Clock(0.01, 123.0), 20.0);  // time does not matter
  RenderModel r = PerMm(0.0);
  const FrameSchedule per_s(r, 0.1);
  EXPECT_DOUBLE_EQ(per_s.Clock(0.5, 0.2), 6.0);  // travel does not matter
  EXPECT_TRUE(per_s.Travels(0.1).empty());       // a replay then takes the snapshots
}

TEST(FrameSchedule, SpansChangeTheRateOverTheirTravel) {
  RenderModel r = PerMm(2.0);
  r.playback = {{0.0, 0.01, 8.0}};
  const FrameSchedule s(r, 0.1);
  EXPECT_DOUBLE_EQ(s.FramesPerMm(0.005), 8.0);
  EXPECT_DOUBLE_EQ(s.FramesPerMm(0.01), 2.0);  // [from, to)
  EXPECT_NEAR(s.Clock(0.005, 0.0), 40.0, 1e-9);
  EXPECT_NEAR(s.Clock(0.01, 0.0), 80.0, 1e-9);
  EXPECT_NEAR(s.Clock(0.1, 0.0), 80.0 + 180.0, 1e-9);
  const std::vector<double> x = s.Travels(0.1);
  ASSERT_EQ(x.size(), 261u);  // frame 0 at the start, 80 in the first cm, 180 after
  EXPECT_DOUBLE_EQ(x.front(), 0.0);
  EXPECT_NEAR(x[80], 0.01, 1e-12);
  EXPECT_NEAR(x.back(), 0.1, 1e-12);
  for (size_t k = 1; k < x.size(); ++k) {
    EXPECT_GT(x[k], x[k - 1]);
    // Each frame where the clock reaches its number.
    EXPECT_NEAR(s.Clock(x[k], 0.0), double(k), 1e-6);
  }
}

TEST(FrameSchedule, APerSecondBaseIsTurnedIntoPerMmByTheSpeed) {
  RenderModel r = PerMm(0.0);  // 30 frames per s at 0.1 m/s: 0.3 frames per mm
  r.playback = {{0.02, 0.03, 3.0}};
  const FrameSchedule s(r, 0.1);
  EXPECT_NEAR(s.Clock(0.02, 0.0), 6.0, 1e-9);
  EXPECT_NEAR(s.Clock(0.03, 0.0), 36.0, 1e-9);
  EXPECT_NEAR(s.Clock(0.04, 0.0), 39.0, 1e-9);
  EXPECT_EQ(s.Travels(0.04).size(), 40u);
}

}  // namespace
}  // namespace furrow
