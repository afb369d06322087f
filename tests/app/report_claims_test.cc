// The report's verdicts follow the data: for each of the paper's claims, a synthetic
// ensemble over the paper's nine cases for which it holds, one for which it does not,
// and one whose errors are too large to tell (app/report_claims.h, app/report_stats.h).
#include "app/report_claims.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "engine/units.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

// A value and its standard error at (A in degrees, V in m/s).
using CaseFunction = std::function<Estimate(double angle_deg, double speed)>;

// A measure of value f(A, V) with a relative standard error.
CaseFunction Relative(std::function<double(double, double)> f, double relative_se) {
  return [f, relative_se](double a, double v) {
    const double value = f(a, v);
    return Estimate{value, relative_se * std::fabs(value)};
  };
}

// The paper's nine cases, 50 seeds each, every measure set by its function (a measure
// without one is 1 ± 0.01).
ReportData NineCases(const std::map<int, CaseFunction>& measures) {
  ReportData d;
  d.name = "synthetic";
  int index = 0;
  for (double a : kPaperAngles) {
    for (double v : kPaperSpeeds) {
      ReportCase c;
      c.index = index;
      c.dir = "case-" + std::to_string(index++);
      c.angle_deg = a;
      c.speed = v;
      c.runs = c.complete = 50;
      for (int q = 0; q < kCaseMeasures; ++q) {
        const auto f = measures.find(q);
        const Estimate e = f == measures.end() ? Estimate{1.0, 0.01} : f->second(a, v);
        c.measures[q] = {e.value, e.se, 50};
      }
      d.cases.push_back(std::move(c));
    }
  }
  return d;
}

double TanA(double angle_deg) { return std::tan(Radians(angle_deg)); }

Verdict VerdictOf(const ReportData& d, ClaimId id) {
  for (const ClaimResult& c : EvaluateClaims(d)) {
    if (c.id == id) {
      // Every verdict comes with the numbers it was computed from and the test used.
      EXPECT_FALSE(c.numbers.empty());
      EXPECT_FALSE(c.test.empty());
      return c.verdict;
    }
  }
  ADD_FAILURE() << "no such claim";
  return Verdict::kNotResolved;
}

const double kSmall = 0.005;  // a relative standard error that resolves every effect here
const double kLarge = 2.0;    // one that resolves none

TEST(ReportClaims, ForcesGrowWithSpeed) {
  auto grows = [](double se) {
    return NineCases({{kMeasureDrag, Relative([](double, double v) { return 20 + 100 * v; }, se)},
                      {kMeasureLift, Relative([](double, double v) { return 10 + 50 * v; }, se)}});
  };
  EXPECT_EQ(VerdictOf(grows(kSmall), ClaimId::kForcesGrowWithSpeed), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(grows(kLarge), ClaimId::kForcesGrowWithSpeed), Verdict::kNotResolved);
  // The drag grows, the lift stays: the claim is about both.
  const ReportData flat_lift =
      NineCases({{kMeasureDrag, Relative([](double, double v) { return 20 + 100 * v; }, kSmall)},
                 {kMeasureLift, Relative([](double, double) { return 10.0; }, kSmall)}});
  EXPECT_EQ(VerdictOf(flat_lift, ClaimId::kForcesGrowWithSpeed), Verdict::kDoesNotHold);
}

TEST(ReportClaims, DragIndependentOfAngle) {
  const ReportData same =
      NineCases({{kMeasureDrag, Relative([](double, double) { return 30.0; }, kSmall)}});
  const ReportData rises =
      NineCases({{kMeasureDrag, Relative([](double a, double) { return 10 + 0.5 * a; }, kSmall)}});
  EXPECT_EQ(VerdictOf(same, ClaimId::kDragIndependentOfAngle), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(rises, ClaimId::kDragIndependentOfAngle), Verdict::kDoesNotHold);
  const ReportData noisy =
      NineCases({{kMeasureDrag, Relative([](double, double) { return 30.0; }, kLarge)}});
  EXPECT_EQ(VerdictOf(noisy, ClaimId::kDragIndependentOfAngle), Verdict::kNotResolved);
}

TEST(ReportClaims, LiftLinearInAngle) {
  const ReportData linear =
      NineCases({{kMeasureLift, Relative([](double a, double) { return 2 + 0.3 * a; }, kSmall)}});
  EXPECT_EQ(VerdictOf(linear, ClaimId::kLiftLinearInAngle), Verdict::kHolds);
  // Rising, but bent: a quarter of the rise off the line at mid-range.
  const ReportData bent = NineCases(
      {{kMeasureLift,
        Relative([](double a, double) { return 5 + 0.01 * (a - 30) * (a - 30); }, kSmall)}});
  EXPECT_EQ(VerdictOf(bent, ClaimId::kLiftLinearInAngle), Verdict::kDoesNotHold);
  const ReportData falls =
      NineCases({{kMeasureLift, Relative([](double a, double) { return 30 - 0.3 * a; }, kSmall)}});
  EXPECT_EQ(VerdictOf(falls, ClaimId::kLiftLinearInAngle), Verdict::kDoesNotHold);
}

TEST(ReportClaims, RatioIsTanA) {
  auto ratio = [](double factor, double se) {
    return NineCases({{kMeasureDragOverLift,
                       Relative([factor](double a, double) { return factor * TanA(a); }, se)}});
  };
  EXPECT_EQ(VerdictOf(ratio(1.0, 0.002), ClaimId::kRatioIsTanA), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(ratio(0.9, 0.002), ClaimId::kRatioIsTanA), Verdict::kDoesNotHold);
  // Equal within errors of 5 %: "exactly" (within 2 %) cannot be told.
  EXPECT_EQ(VerdictOf(ratio(1.0, 0.05), ClaimId::kRatioIsTanA), Verdict::kNotResolved);
  const ReportData one_off = NineCases(
      {{kMeasureDragOverLift,
        Relative([](double a, double v) { return (a == 45 && v == 0.1 ? 1.1 : 1.0) * TanA(a); },
                 0.002)}});
  EXPECT_EQ(VerdictOf(one_off, ClaimId::kRatioIsTanA), Verdict::kDoesNotHold);
}

TEST(ReportClaims, ReposeConstant) {
  const ReportData constant =
      NineCases({{kMeasureRepose, Relative([](double, double) { return 24.0; }, kSmall)}});
  const ReportData with_angle = NineCases(
      {{kMeasureRepose, Relative([](double a, double) { return 10 + 0.4 * a; }, kSmall)}});
  const ReportData with_speed =
      NineCases({{kMeasureRepose, Relative([](double, double v) { return 20 + 40 * v; }, kSmall)}});
  EXPECT_EQ(VerdictOf(constant, ClaimId::kReposeConstant), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(with_angle, ClaimId::kReposeConstant), Verdict::kDoesNotHold);
  EXPECT_EQ(VerdictOf(with_speed, ClaimId::kReposeConstant), Verdict::kDoesNotHold);
}

TEST(ReportClaims, WedgeMassIndependentOfSpeed) {
  const ReportData same =
      NineCases({{kMeasureWedgeMass, Relative([](double a, double) { return 0.02 * a; }, kSmall)}});
  const ReportData grows = NineCases(
      {{kMeasureWedgeMass, Relative([](double a, double v) { return 0.02 * a + 5 * v; }, kSmall)}});
  EXPECT_EQ(VerdictOf(same, ClaimId::kWedgeMassIndependentOfSpeed), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(grows, ClaimId::kWedgeMassIndependentOfSpeed), Verdict::kDoesNotHold);
}

TEST(ReportClaims, InertialNumberNearThePlateAndInTheBed) {
  auto shares = [](double near_above, double bed_below, double se) {
    return NineCases({{kMeasureNearAbove,
                       [=](double, double) {
                         return Estimate{near_above, se};
                       }},
                      {kMeasureBedBelow, [=](double, double) {
                         return Estimate{bed_below, se};
                       }}});
  };
  const ReportData paper = shares(0.9, 0.8, 0.02);
  EXPECT_EQ(VerdictOf(paper, ClaimId::kInertialAboveNearPlate), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(paper, ClaimId::kInertialBelowInMostOfBed), Verdict::kHolds);
  const ReportData reversed = shares(0.1, 0.2, 0.02);
  EXPECT_EQ(VerdictOf(reversed, ClaimId::kInertialAboveNearPlate), Verdict::kDoesNotHold);
  EXPECT_EQ(VerdictOf(reversed, ClaimId::kInertialBelowInMostOfBed), Verdict::kDoesNotHold);
  const ReportData half = shares(0.55, 0.45, 0.1);
  EXPECT_EQ(VerdictOf(half, ClaimId::kInertialAboveNearPlate), Verdict::kNotResolved);
  EXPECT_EQ(VerdictOf(half, ClaimId::kInertialBelowInMostOfBed), Verdict::kNotResolved);
}

// The bed's claim also says, per Fig. 8 case, where the bed turns mostly quasi-static
// and in how many runs it does; a case with no such distance says nothing of it.
TEST(ReportClaims, TheBedsClaimSaysWhereTheBedTurnsQuasiStatic) {
  ReportData d = NineCases({{kMeasureQuasiFrom, [](double a, double) {
                               return Estimate{a / 2.0, 0.5};
                             }}});
  for (ReportCase& c : d.cases) {
    c.measures[kMeasureQuasiFrom].n = 48;
    if (c.angle_deg == 30.0) c.measures[kMeasureQuasiFrom] = {};
  }
  std::string numbers;
  for (const ClaimResult& c : EvaluateClaims(d)) {
    if (c.id == ClaimId::kInertialBelowInMostOfBed) numbers = c.numbers;
  }
  EXPECT_THAT(numbers, ::testing::HasSubstr("V = 0.2: 1.000 ± 0.010 → holds (mostly quasi-static "
                                            "from 30.00 ± 0.50 d of the plate on, 48 of 50 runs)"));
  EXPECT_THAT(numbers, ::testing::HasSubstr("from 22.50 ± 0.50 d"));
  EXPECT_THAT(numbers, ::testing::EndsWith("V = 0.02: 1.000 ± 0.010 → holds"));
}

TEST(ReportClaims, InertialNumberGrowsWithSpeed) {
  const ReportData grows = NineCases(
      {{kMeasureNearI, Relative([](double, double v) { return 1e-3 + 0.05 * v; }, kSmall)}});
  const ReportData flat =
      NineCases({{kMeasureNearI, Relative([](double, double) { return 5e-3; }, kSmall)}});
  EXPECT_EQ(VerdictOf(grows, ClaimId::kInertialGrowsWithSpeed), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(flat, ClaimId::kInertialGrowsWithSpeed), Verdict::kDoesNotHold);
}

TEST(ReportClaims, PhiDGrowsWithAngleAndSpeed) {
  // The paper's own Table 1 as the ensemble.
  const ReportData table1 = NineCases({{kMeasurePhiD, [](double a, double v) {
                                          for (int i = 0; i < 3; ++i) {
                                            for (int j = 0; j < 3; ++j) {
                                              if (kPaperAngles[j] == a && kPaperSpeeds[i] == v) {
                                                return Estimate{kPaperPhiD[i][j], 0.2};
                                              }
                                            }
                                          }
                                          return Estimate{};
                                        }}});
  EXPECT_EQ(VerdictOf(table1, ClaimId::kPhiDGrowsWithAngleAndSpeed), Verdict::kHolds);
  // Growing with A only.
  const ReportData angle_only =
      NineCases({{kMeasurePhiD, Relative([](double a, double) { return a / 3; }, kSmall)}});
  EXPECT_EQ(VerdictOf(angle_only, ClaimId::kPhiDGrowsWithAngleAndSpeed), Verdict::kDoesNotHold);
}

TEST(ReportClaims, ThePapersConsistencyLiftFallsWithAngle) {
  // A drag independent of A and a ratio of tan A: the lift is drag / tan A, and falls.
  const ReportData consistent = NineCases(
      {{kMeasureDrag, Relative([](double, double) { return 30.0; }, kSmall)},
       {kMeasureLift, Relative([](double a, double) { return 30.0 / TanA(a); }, kSmall)}});
  EXPECT_EQ(VerdictOf(consistent, ClaimId::kConsistencyLiftFalls), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(consistent, ClaimId::kDragIndependentOfAngle), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(consistent, ClaimId::kLiftLinearInAngle), Verdict::kDoesNotHold);
  const ReportData rising =
      NineCases({{kMeasureLift, Relative([](double a, double) { return 2 + 0.3 * a; }, kSmall)}});
  EXPECT_EQ(VerdictOf(rising, ClaimId::kConsistencyLiftFalls), Verdict::kDoesNotHold);
}

TEST(ReportClaims, OneCaseResolvesNoTrend) {
  ReportData one = NineCases({});
  one.cases.resize(1);
  int trends = 0;
  for (const ClaimResult& c : EvaluateClaims(one)) {
    // A case on its own is tested against tan A and against the shares; nothing that
    // compares cases can be told.
    if (c.id == ClaimId::kRatioIsTanA || c.id == ClaimId::kInertialAboveNearPlate ||
        c.id == ClaimId::kInertialBelowInMostOfBed) {
      continue;
    }
    ++trends;
    EXPECT_EQ(c.verdict, Verdict::kNotResolved) << c.claim << ": " << c.numbers;
    EXPECT_THAT(c.numbers, HasSubstr("in the study")) << c.claim;
  }
  EXPECT_EQ(trends, 8);
  // Its ratio 1 against tan 30° = 0.577 is told apart.
  EXPECT_EQ(VerdictOf(one, ClaimId::kRatioIsTanA), Verdict::kDoesNotHold);
}

TEST(ReportClaims, TheNumbersNameEachCaseAndTheTest) {
  const ReportData d = NineCases({});
  const std::vector<ClaimResult> claims = EvaluateClaims(d);
  ASSERT_EQ(claims.size(), 11u);
  const ClaimResult& ratio = claims[3];
  EXPECT_EQ(ratio.id, ClaimId::kRatioIsTanA);
  EXPECT_THAT(ratio.numbers, HasSubstr("A = 30°, V = 0.02"));
  EXPECT_THAT(ratio.numbers, HasSubstr("pooled"));
  EXPECT_THAT(ratio.test, HasSubstr("exactly"));
}

TEST(ReportStats, AWeightedLineRecoversItsSlopeAndTheTestsAreThreeWay) {
  const std::vector<double> x = {0.02, 0.1, 0.2};
  const std::vector<Estimate> y = {{12, 0.1}, {20, 0.1}, {30, 0.1}};  // 10 + 100 V
  const Trend t = FitTrend(x, y);
  ASSERT_TRUE(t.ok);
  EXPECT_NEAR(t.change.value, 18.0, 1e-9);
  EXPECT_GT(t.change.se, 0.0);
  EXPECT_EQ(TestIncreases(t.change, t.level, 0.1), Verdict::kHolds);
  EXPECT_EQ(TestDecreases(t.change, t.level, 0.1), Verdict::kDoesNotHold);
  EXPECT_EQ(TestIndependent(t.change, t.level, 0.1), Verdict::kDoesNotHold);
  EXPECT_EQ(TestIndependent({0.0, 5.0}, 20.0, 0.1), Verdict::kNotResolved);
  EXPECT_EQ(TestExact({0.001, 0.001}, 0.02), Verdict::kHolds);
  EXPECT_EQ(TestExact({0.05, 0.001}, 0.02), Verdict::kDoesNotHold);
  // One point, or no error: no trend, said why.
  const Trend none = FitTrend({0.1}, {{20, 0.1}});
  EXPECT_FALSE(none.ok);
  EXPECT_THAT(none.why_not, HasSubstr("levels"));
  EXPECT_FALSE(FitTrend(x, {{12, 0}, {20, 0}, {30, 0}}).ok);
}

TEST(ReportStats, FormatEstimateFollowsTheError) {
  // Two significant digits of the error, the value to the same decimal.
  EXPECT_EQ(FormatEstimate(12.3456, 0.42), "12.35 ± 0.42");
  EXPECT_EQ(FormatEstimate(12.3456, 4.2), "12.3 ± 4.2");
  EXPECT_EQ(FormatEstimate(1234.7, 42.0), "1235 ± 42");
  EXPECT_EQ(FormatEstimate(std::nan(""), 1.0), "n/a");
}

}  // namespace
}  // namespace furrow
