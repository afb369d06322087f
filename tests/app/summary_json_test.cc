#include "app/summary_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "app/run_file.h"  // IoError
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

ForceLogRow Row(double time, double x, double drag, double lift) {
  ForceLogRow row;
  row.time = time;
  row.plate_x = x;
  row.drag = drag;
  row.lift = lift;
  return row;
}

// Travel 0.1 m in two windows [0, 0.05) and [0.05, 0.1]. By hand:
//   window 0: rows at x = 0 and 0.02: drag (1 + 3) / 2 = 2, lift (2 + 2) / 2 = 2
//   window 1: rows at x = 0.05 and 0.1: drag (5 + 7) / 2 = 6, lift (4 + 4) / 2 = 4
//   whole: drag 16 / 4 = 4, lift 12 / 4 = 3
// Excluded: the relaxation row (time < 0) and the row beyond the travel.
std::vector<ForceLogRow> HandRows() {
  return {Row(-0.01, 0.0, 100.0, 100.0), Row(0.0, 0.0, 1.0, 2.0), Row(0.2, 0.02, 3.0, 2.0),
          Row(0.5, 0.05, 5.0, 4.0),      Row(1.0, 0.1, 7.0, 4.0), Row(1.1, 0.11, 100.0, 100.0)};
}

TEST(ComputeTravelWindows, MatchesHandComputedAverages) {
  const double angle = std::numbers::pi / 4.0;
  TravelAverages averages = ComputeTravelWindows(HandRows(), 0.1, 2, angle);
  ASSERT_EQ(averages.windows.size(), 2u);
  const TravelWindow& w0 = averages.windows[0];
  const TravelWindow& w1 = averages.windows[1];
  EXPECT_EQ(w0.x_begin, 0.0);
  EXPECT_EQ(w0.x_end, 0.05);
  EXPECT_EQ(w1.x_begin, 0.05);
  EXPECT_EQ(w1.x_end, 0.1);
  EXPECT_EQ(w0.samples, 2);
  EXPECT_EQ(w1.samples, 2);
  // Sums of a few small integers divided by 2 or 4 are exact in binary.
  EXPECT_EQ(w0.mean_drag, 2.0);
  EXPECT_EQ(w0.mean_lift, 2.0);
  EXPECT_EQ(w0.drag_over_lift, 1.0);
  EXPECT_EQ(w1.mean_drag, 6.0);
  EXPECT_EQ(w1.mean_lift, 4.0);
  EXPECT_EQ(w1.drag_over_lift, 1.5);
  EXPECT_EQ(averages.whole.samples, 4);
  EXPECT_EQ(averages.whole.mean_drag, 4.0);
  EXPECT_EQ(averages.whole.mean_lift, 3.0);
  EXPECT_EQ(averages.whole.x_begin, 0.0);
  EXPECT_EQ(averages.whole.x_end, 0.1);
  // tan(pi/4) is 1 to within one rounding of pi/4.
  EXPECT_NEAR(w0.tan_angle, 1.0, 1e-15);
}

TEST(ComputeTravelWindows, EmptyWindowIsNaNAndNullInJson) {
  // Four windows of 0.025 m: x = 0, 0.02 in the first, none in [0.025, 0.05), x = 0.05 in the
  // third, x = 0.1 (the end of the travel) in the last.
  TravelAverages averages = ComputeTravelWindows(HandRows(), 0.1, 4, 0.5);
  ASSERT_EQ(averages.windows.size(), 4u);
  EXPECT_EQ(averages.windows[0].samples, 2);
  EXPECT_EQ(averages.windows[1].samples, 0);
  EXPECT_EQ(averages.windows[2].samples, 1);
  EXPECT_EQ(averages.windows[3].samples, 1);
  EXPECT_EQ(averages.windows[2].mean_drag, 5.0);
  EXPECT_EQ(averages.windows[3].mean_drag, 7.0);
  EXPECT_TRUE(std::isnan(averages.windows[1].mean_drag));
  nlohmann::json json = ToJson(averages.windows[1]);
  EXPECT_TRUE(json["mean_drag_N_per_m"].is_null());
  EXPECT_TRUE(json["drag_over_lift"].is_null());
  EXPECT_EQ(json["samples"], 0);
}

TEST(ComputeTravelWindows, RejectsBadArguments) {
  EXPECT_THROW(ComputeTravelWindows(HandRows(), 0.0, 2, 0.5), std::invalid_argument);
  EXPECT_THROW(ComputeTravelWindows(HandRows(), 0.1, 0, 0.5), std::invalid_argument);
}

class SummaryJsonTest : public testing_support::TestFolder {
 protected:
};

TEST_F(SummaryJsonTest, WritesEveryFieldAndLeavesNoTemporaryFile) {
  RunSummary s;
  s.scene_name = "paper_A60_V0.2";
  s.seed = 3;
  s.version = "0.1.0";
  s.status = RunStatus::kUnstable;
  s.status_message = "step 120: overlap 0.31 > 0.25; lower time.dt_fraction";
  s.grain_count = 3012;
  s.packing_fraction = 0.8391;
  s.dt = 6.2e-5;
  s.dt_over_tc = 0.07;
  s.plate_angle = std::numbers::pi / 3.0;
  s.plate_speed = 0.2;
  s.travel = 0.1;
  s.steps = 20000;
  s.wall_time = 12.5;
  s.particle_steps_per_second = 3012.0 * 20000 / 12.5;
  s.forces = ComputeTravelWindows(HandRows(), 0.1, 2, s.plate_angle);
  s.extra["phi_d_deg"] = 16.0;
  const std::string path = (dir_ / "summary.json").string();
  WriteSummaryJson(path, s);

  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scene"], "paper_A60_V0.2");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["version"], "0.1.0");
  EXPECT_EQ(j["status"]["state"], "unstable");
  EXPECT_EQ(j["status"]["message"], s.status_message);
  EXPECT_EQ(j["grain_count"], 3012);
  EXPECT_EQ(j["packing_fraction"], 0.8391);
  EXPECT_EQ(j["dt_s"], 6.2e-5);
  EXPECT_EQ(j["dt_over_tc"], 0.07);
  EXPECT_NEAR(j["plate_angle_deg"].get<double>(), 60.0, 1e-12);
  EXPECT_EQ(j["steps"], 20000);
  EXPECT_EQ(j["wall_time_s"], 12.5);
  EXPECT_EQ(j["particle_steps_per_second"], 3012.0 * 20000 / 12.5);
  ASSERT_EQ(j["travel_windows"].size(), 2u);
  EXPECT_EQ(j["travel_windows"][1]["mean_drag_N_per_m"], 6.0);
  EXPECT_EQ(j["travel_windows"][1]["x_begin_m"], 0.05);
  EXPECT_EQ(j["whole_travel"]["mean_lift_N_per_m"], 3.0);
  EXPECT_NEAR(j["whole_travel"]["tan_A"].get<double>(), std::sqrt(3.0), 1e-14);
  EXPECT_EQ(j["extra"]["phi_d_deg"], 16.0);

  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1) << "the temporary file was renamed away";
}

TEST_F(SummaryJsonTest, UnwritablePathIsAnIoError) {
  const std::string path = (dir_ / "missing" / "summary.json").string();
  try {
    WriteSummaryJson(path, RunSummary{});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path));
  }
}

}  // namespace
}  // namespace furrow
