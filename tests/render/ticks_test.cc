#include "render/ticks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace furrow {
namespace {

std::vector<std::string> Labels(const std::vector<Tick>& ticks) {
  std::vector<std::string> out;
  for (const Tick& t : ticks) out.push_back(t.label);
  return out;
}

TEST(NiceStep, OneTwoFive) {
  EXPECT_DOUBLE_EQ(NiceStep(100.0, 5), 20.0);
  EXPECT_DOUBLE_EQ(NiceStep(1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(NiceStep(0.37, 4), 0.1);
  EXPECT_DOUBLE_EQ(NiceStep(250.0, 5), 50.0);
  EXPECT_DOUBLE_EQ(NiceStep(7.0, 7), 1.0);
  EXPECT_DOUBLE_EQ(NiceStep(0.0, 5), 1.0);  // degenerate: still a step
}

TEST(NiceRange, WidensToNiceBounds) {
  double lo = 0.3, hi = 97.2;
  NiceRange(&lo, &hi, 5);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 100.0);
  lo = -4.0;
  hi = 126.0;
  NiceRange(&lo, &hi, 5);
  EXPECT_DOUBLE_EQ(lo, -20.0);  // step 20: 130 / 5 = 26 rounds to 20
  EXPECT_DOUBLE_EQ(hi, 140.0);
  lo = hi = 3.0;  // a flat series
  NiceRange(&lo, &hi, 5);
  EXPECT_LT(lo, 3.0);
  EXPECT_GT(hi, 3.0);
  lo = NAN;
  NiceRange(&lo, &hi, 5);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 1.0);
}

TEST(LinearTicks, ValuesPositionsLabels) {
  const std::vector<Tick> t = LinearTicks(0.0, 100.0, 5);
  EXPECT_THAT(Labels(t), testing::ElementsAre("0", "20", "40", "60", "80", "100"));
  EXPECT_DOUBLE_EQ(t[2].position, 0.4);
  const std::vector<Tick> s = LinearTicks(-0.06, 0.06, 5);
  EXPECT_THAT(Labels(s), testing::ElementsAre("\u22120.06", "\u22120.04", "\u22120.02", "0.00",
                                              "0.02", "0.04", "0.06"));
  // Ticks inside a range that does not start on one.
  const std::vector<Tick> u = LinearTicks(0.013, 0.097, 4);
  EXPECT_THAT(Labels(u), testing::ElementsAre("0.02", "0.04", "0.06", "0.08"));
  EXPECT_NEAR(u[0].position, (0.02 - 0.013) / (0.097 - 0.013), 1e-12);
  EXPECT_TRUE(LinearTicks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(LinearTicks(NAN, 1.0, 5).empty());
}

TEST(LinearTicksAtMost, SmallestStepWithinTheCount) {
  // -10.5 .. 132.6 with room for 3 ticks: step 50 gives 0, 50, 100.
  EXPECT_THAT(Labels(LinearTicksAtMost(-10.5, 132.6, 3)), testing::ElementsAre("0", "50", "100"));
  // Room for 6: step 20 gives 7 ticks (0 .. 120), one too many, and there is no 1-2-5 step
  // between 20 and 50.
  EXPECT_EQ(LinearTicksAtMost(-10.5, 132.6, 6).size(), 3u);
  EXPECT_EQ(LinearTicksAtMost(-10.5, 132.6, 7).size(), 7u);
  EXPECT_THAT(Labels(LinearTicksAtMost(0.0, 100.0, 6)), testing::ElementsAre("0", "20", "40", "60", "80", "100"));
  for (int n = 2; n <= 12; ++n) EXPECT_LE(LinearTicksAtMost(0.0, 0.1, n).size(), size_t(n)) << n;
  EXPECT_TRUE(LinearTicksAtMost(1.0, 1.0, 5).empty());
}

TEST(FormatTick, DecimalsFromTheStep) {
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(120.0, 20.0), "120");
  EXPECT_EQ(FormatTick(-3.0, 1.0), "\u22123");
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");  // no negative zero
  EXPECT_EQ(FormatTick(0.005, 0.005), "0.005");
}

TEST(LogTicks, DecadesWithSuperscriptLabels) {
  const std::vector<Tick> t = LogTicks(1e-5, 1.0, 8);
  EXPECT_THAT(Labels(t), testing::ElementsAre("10\u207b\u2075", "10\u207b\u2074",
                                              "10\u207b\u00b3", "10\u207b\u00b2",
                                              "10\u207b\u00b9", "10\u2070"));
  EXPECT_NEAR(t[2].position, 0.4, 1e-12);  // 1e-3 is 2 of 5 decades up
  EXPECT_DOUBLE_EQ(t[2].value, 1e-3);
}

TEST(LogTicks, ThinnedWhenThereAreManyDecades) {
  const std::vector<Tick> t = LogTicks(1e-12, 1.0, 5);
  EXPECT_LE(t.size(), 5u);
  EXPECT_EQ(t.front().label, "10\u207b\u00b9\u00b2");
}

TEST(LogTicks, FewDecadesFallBackToLinearAtLogPositions) {
  const std::vector<Tick> t = LogTicks(2.0, 30.0, 5);
  ASSERT_GE(t.size(), 2u);
  for (const Tick& k : t) {
    EXPECT_NEAR(k.position, (std::log10(k.value) - std::log10(2.0)) / (std::log10(30.0) - std::log10(2.0)), 1e-12);
  }
  EXPECT_TRUE(LogTicks(-1.0, 10.0, 5).empty());
}

TEST(PowerOfTenLabel, Superscripts) {
  EXPECT_EQ(PowerOfTenLabel(-3), "10\u207b\u00b3");
  EXPECT_EQ(PowerOfTenLabel(0), "10\u2070");
  EXPECT_EQ(PowerOfTenLabel(12), "10\u00b9\u00b2");
}

}  // namespace
}  // namespace furrow
