// The ensemble's arithmetic on synthetic runs: each run's bin means, then the mean and the
// standard error over runs, with numbers chosen so that the expected values are exact.
#include "app/study_ensemble.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ForceLogRow Row(double time, double x, double drag, double lift) {
  ForceLogRow row;
  row.time = time;
  row.plate_x = x;
  row.drag = drag;
  row.lift = lift;
  return row;
}

// A run over 0.01 m in 5 bins of 2 mm whose drag is `base` + 10 k in bin k (two rows a bin,
// base + 10 k -+ 1) and lift 2 drag; plus relaxation rows and one row beyond the travel,
// which must not count.
EnsembleRun SyntheticRun(double base) {
  EnsembleRun run;
  run.rows.push_back(Row(-0.01, 0.0, 1e6, 1e6));
  for (int k = 0; k < 5; ++k) {
    for (double d : {-1.0, 1.0}) {
      const double drag = base + 10 * k + d;
      run.rows.push_back(Row(0.1 * k, 0.002 * k + 0.0005 + 0.0005 * (d + 1), drag, 2 * drag));
    }
  }
  run.rows.push_back(Row(1.0, 0.0101, 1e6, 1e6));
  return run;
}

TEST(StudyEnsembleTest, MeanAndStandardErrorAreExact) {
  const BinStats two = MeanAndStandardError({1.0, 3.0});
  EXPECT_EQ(two.n, 2);
  EXPECT_EQ(two.mean, 2.0);
  EXPECT_EQ(two.se, 1.0);  // sd = sqrt(2), se = sd / sqrt(2)
  const BinStats three = MeanAndStandardError({2.0, 4.0, 6.0});
  EXPECT_EQ(three.mean, 4.0);
  EXPECT_EQ(three.se, 2.0 / std::sqrt(3.0));  // sd = sqrt(8 / 2) = 2
  // NaN values are runs without a value: skipped.
  const BinStats skipped = MeanAndStandardError({2.0, kNaN, 6.0, kNaN, 4.0});
  EXPECT_EQ(skipped.n, 3);
  EXPECT_EQ(skipped.mean, 4.0);
  EXPECT_EQ(skipped.se, 2.0 / std::sqrt(3.0));
  const BinStats one = MeanAndStandardError({5.0});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 5.0);
  EXPECT_TRUE(std::isnan(one.se));
  const BinStats none = MeanAndStandardError({kNaN});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(StudyEnsembleTest, TheStandardErrorDoesNotCancelForLargeMeans) {
  // sum(v^2) - n mean^2 would lose every digit here.
  const BinStats s = MeanAndStandardError({1e9 + 1.0, 1e9 + 3.0});
  EXPECT_EQ(s.mean, 1e9 + 2.0);
  EXPECT_EQ(s.se, 1.0);
}

TEST(StudyEnsembleTest, BinsFollowTheSummaryWindowsRule) {
  EXPECT_EQ(TravelBin(0.0, 0.01, 5), 0);
  EXPECT_EQ(TravelBin(0.0019, 0.01, 5), 0);
  EXPECT_EQ(TravelBin(0.002, 0.01, 5), 1);  // a bin's lower edge belongs to it
  EXPECT_EQ(TravelBin(0.01, 0.01, 5), 4);   // the end of travel to the last bin
  EXPECT_EQ(TravelBin(0.0101, 0.01, 5), -1);
  EXPECT_EQ(TravelBin(-1e-9, 0.01, 5), -1);
  EXPECT_EQ(TravelBin(kNaN, 0.01, 5), -1);
  EXPECT_THROW(TravelBin(0.0, 0.0, 5), std::invalid_argument);
  EXPECT_THROW(TravelBin(0.0, 0.01, 0), std::invalid_argument);
  EXPECT_EQ(CurveBins(0.1, 0.002), 50);
  EXPECT_EQ(CurveBins(0.01, 0.002), 5);
  EXPECT_EQ(CurveBins(0.01, 0.05), 1);
}

TEST(StudyEnsembleTest, ARunIsAveragedOverEachBinFirst) {
  const auto means = RunBinMeans(SyntheticRun(100.0), 0.01, 5);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(means[kDrag][k], 100.0 + 10 * k) << k;
    EXPECT_EQ(means[kLift][k], 2 * (100.0 + 10 * k)) << k;
    EXPECT_TRUE(std::isnan(means[kPileHeight][k]));  // no snapshots
  }
}

TEST(StudyEnsembleTest, TheEnsembleIsTheMeanAndErrorOfTheRunsBinMeans) {
  // Runs with base 100, 102, 104: bin k has the run means 100 + 10 k + {0, 2, 4}.
  std::vector<EnsembleRun> runs = {SyntheticRun(100.0), SyntheticRun(102.0), SyntheticRun(104.0)};
  // Snapshot measures: two in bin 1 of the first run (averaged first), one in the second,
  // none measured (NaN) in the third.
  runs[0].snapshots = {{0.0025, 0.010, 20.0, 40.0, 1.0}, {0.0035, 0.030, 30.0, 50.0, 3.0}};
  runs[1].snapshots = {{0.003, 0.040, 33.0, 55.0, 6.0}};
  runs[2].snapshots = {{0.003, kNaN, kNaN, kNaN, kNaN}};
  const BinnedEnsemble e = ComputeBinnedEnsemble(runs, 0.01, 5);
  ASSERT_EQ(e.x_begin.size(), 5u);
  EXPECT_EQ(e.x_begin[1], 0.002);
  EXPECT_EQ(e.x_end[4], 0.01);
  for (int k = 0; k < 5; ++k) {
    const BinStats& drag = e.stats[kDrag][k];
    EXPECT_EQ(drag.n, 3);
    EXPECT_EQ(drag.mean, 102.0 + 10 * k) << k;
    EXPECT_EQ(drag.se, 2.0 / std::sqrt(3.0)) << k;  // sd of {0, 2, 4} is 2
    EXPECT_EQ(e.stats[kLift][k].mean, 2 * (102.0 + 10 * k)) << k;
  }
  // Pile height in bin 1: run means 0.02 and 0.04, n = 2.
  const BinStats& h = e.stats[kPileHeight][1];
  EXPECT_EQ(h.n, 2);
  EXPECT_EQ(h.mean, (0.5 * (0.010 + 0.030) + 0.040) / 2);
  const BinStats& repose = e.stats[kRepose][1];
  EXPECT_EQ(repose.mean, 29.0);  // (25 + 33) / 2
  EXPECT_EQ(repose.se, 4.0);     // sd = 4 sqrt(2), se = sd / sqrt(2)
  EXPECT_EQ(e.stats[kTheta][1].mean, 50.0);
  EXPECT_EQ(e.stats[kWedgeMass][1].mean, 4.0);
  EXPECT_EQ(e.stats[kWedgeMass][1].se, 2.0);
  EXPECT_EQ(e.stats[kPileHeight][0].n, 0);
  EXPECT_TRUE(std::isnan(e.stats[kPileHeight][0].mean));
}

TEST(StudyEnsembleTest, TheSnapshotAtTheEndOfTheTravelIsInTheLastBin) {
  // Taken after the last step, a little past the travel; the force row there is not averaged
  // (summary.json's rule), the snapshot is.
  EnsembleRun run = SyntheticRun(100.0);
  run.snapshots = {{0.010008, 0.05, 30.0, 45.0, 2.0}};
  const auto means = RunBinMeans(run, 0.01, 5);
  EXPECT_EQ(means[kPileHeight][4], 0.05);
  EXPECT_EQ(means[kDrag][4], 140.0);
}

TEST(StudyEnsembleTest, ARunWithoutAForceLogCountsInNoBin) {
  std::vector<EnsembleRun> runs = {SyntheticRun(100.0), EnsembleRun{}, SyntheticRun(104.0)};
  const BinnedEnsemble e = ComputeBinnedEnsemble(runs, 0.01, 5);
  EXPECT_EQ(e.stats[kDrag][0].n, 2);
  EXPECT_EQ(e.stats[kDrag][0].mean, 102.0);
  EXPECT_EQ(e.stats[kDrag][0].se, 2.0);
}

TEST(StudyEnsembleTest, TheOrderOfTheRunsIsTheOnlyOrder) {
  // The same runs in the same order give the same bits, however often.
  const std::vector<EnsembleRun> runs = {SyntheticRun(100.1), SyntheticRun(102.7),
                                         SyntheticRun(104.3)};
  const BinnedEnsemble a = ComputeBinnedEnsemble(runs, 0.01, 5);
  const BinnedEnsemble b = ComputeBinnedEnsemble(runs, 0.01, 5);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a.stats[kDrag][k].mean, b.stats[kDrag][k].mean);
    EXPECT_EQ(a.stats[kDrag][k].se, b.stats[kDrag][k].se);
  }
}

}  // namespace
}  // namespace furrow
