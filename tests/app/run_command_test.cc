// The command line end to end: `furrow run` on a small scene, its exit codes and files,
// what a stopped run leaves behind, and the commands that read a finished run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "app/force_csv.h"
#include "app/run_file.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing_support::kTiny;

using testing_support::Furrow;
using Result = testing_support::ShellResult;

class RunCommandTest : public testing_support::TestFolder {
 protected:
  std::string Out(const std::string& name = "run") const { return (dir_ / name).string(); }
  // The tiny scene with its bed cached inside the test's folder.
  std::string Tiny(const std::string& extra = "", const std::string& out = "run") const {
    return "run " + kTiny + " -q --force -o " + Out(out) + " --set 'bed.cache_dir=\"" +
           (dir_ / "cache").string() + "\"' " + extra;
  }
  nlohmann::json Summary(const std::string& out = "run") const {
    std::ifstream in(Out(out) + "/summary.json");
    return nlohmann::json::parse(in);
  }
};

TEST_F(RunCommandTest, ARunWritesItsFiles) {
  const Result r = Furrow(Tiny());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* file : {"run.h5", "forces.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(Out() + "/" + file)) << file;
  }
  const nlohmann::json s = Summary();
  EXPECT_EQ(s["status"]["state"], "complete");
  EXPECT_EQ(s["scene"], "tiny");
  // The frictionless plate: the force on its flat faces lies along their normal, so drag /
  // lift without the rounded edges' share is tan 60 deg (Eqs. 7, 8); the total is
  // measured, with the edges' share reported.
  const nlohmann::json& w = s["travel_windows"][0];
  const double face_drag =
      w["mean_drag_N_per_m"].get<double>() - w["mean_edge_drag_N_per_m"].get<double>();
  const double face_lift =
      w["mean_lift_N_per_m"].get<double>() - w["mean_edge_lift_N_per_m"].get<double>();
  EXPECT_NEAR(face_drag / face_lift, std::sqrt(3.0), 1e-9);
  EXPECT_GE(w["edge_share"].get<double>(), 0.0);
  EXPECT_TRUE(s["energy"]["relative_balance_error"].is_number());
  // The force log is in both files, row for row.
  const std::vector<ForceLogRow> csv = ForceCsv::Read(Out() + "/forces.csv");
  const std::vector<ForceLogRow> h5 = RunFile::ReadSeries(Out() + "/run.h5");
  ASSERT_EQ(csv.size(), h5.size());
  ASSERT_GT(csv.size(), 100u);  // 0.1 s of plowing + relaxation, a row per ms
  EXPECT_EQ(csv.back().drag, h5.back().drag);
  EXPECT_NEAR(csv.back().plate_x, 0.01, 1e-6);
  EXPECT_LT(csv.front().time, 0.0);  // relaxation rows come first, at negative times
  // Snapshots every 5 mm of travel: at 0, 5 and 10 mm.
  EXPECT_EQ(RunFile::SnapshotCount(Out() + "/run.h5"), 3);
}

TEST_F(RunCommandTest, SameSeedSameForces) {
  ASSERT_EQ(Furrow(Tiny()).code, 0);
  const auto first = ForceCsv::Read(Out() + "/forces.csv");
  ASSERT_EQ(Furrow(Tiny()).code, 0);  // the second run takes the cached bed
  const auto second = ForceCsv::Read(Out() + "/forces.csv");
  ASSERT_EQ(first.size(), second.size());
  for (size_t k = 0; k < first.size(); ++k) ASSERT_EQ(first[k].drag, second[k].drag) << k;
  ASSERT_EQ(Furrow(Tiny("--seed 4")).code, 0);
  const auto other = ForceCsv::Read(Out() + "/forces.csv");
  EXPECT_NE(other.back().drag, first.back().drag);
}

TEST_F(RunCommandTest, BadInputRunsNothingAndWritesNothing) {
  const Result r = Furrow(Tiny("--set plate.angle=180"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("--set:1:"));
  EXPECT_THAT(r.output, HasSubstr("plate.angle"));
  EXPECT_FALSE(fs::exists(Out()));
  const Result missing = Furrow("run " + Out("nope.toml") + " -o " + Out());
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.output, HasSubstr("nope.toml:1:1"));
  EXPECT_FALSE(fs::exists(Out()));
  EXPECT_EQ(Furrow("run").code, 2);  // no scene: the command line is refused
}

TEST_F(RunCommandTest, AnUnstableRunStopsWithCodeThreeAndKeepsItsFiles) {
  // A plate 20 times softer than the grains: pushing the pile, its contacts overlap
  // beyond the bound (a tenth of the force the paper's plate feels needs 2 cm of overlap).
  ASSERT_EQ(Furrow(Tiny()).code, 0);  // the bed, settled and cached
  const Result r =
      Furrow(Tiny("--set plate.stiffness_factor=0.05 --set 'watchdog.on_overlap=\"stop\"'"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("unstable at step"));
  EXPECT_THAT(r.output, HasSubstr("watchdog.max_overlap"));
  EXPECT_EQ(Summary()["status"]["state"], "unstable");
  const auto status = RunFile::ReadMetaAttribute(Out() + "/run.h5", "status");
  ASSERT_TRUE(status.has_value());
  EXPECT_THAT(std::get<std::string>(*status), HasSubstr("unstable"));
  EXPECT_GT(ForceCsv::Read(Out() + "/forces.csv").size(), 10u);
}

// Issue 11: the same soft plate under the default watchdog.on_overlap = "warn" is not an
// instability: the energy balance holds, the run completes, says so and records its
// largest overlap.
TEST_F(RunCommandTest, SoftGrainsUnderLoadWarnAndTheRunCompletes) {
  const Result r = Furrow(Tiny("--set plate.stiffness_factor=0.05"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("beyond watchdog.max_overlap = 0.5, with the energy balance "
                                  "intact: soft grains under load"));
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary["status"]["state"], "complete");
  const nlohmann::json& peak = summary["extra"]["largest_overlap"];
  EXPECT_GT(peak["ratio"].get<double>(), 0.5);
  EXPECT_LE(peak["ratio"].get<double>(), 1.0);
  EXPECT_EQ(peak["bound"].get<double>(), 0.5);
  EXPECT_TRUE(peak["beyond_bound"].get<bool>());
  // The force log's rows are looked at by the watchdog too: none above the peak.
  double logged = 0.0;
  for (const ForceLogRow& row : ForceCsv::Read(Out() + "/forces.csv")) {
    logged = std::max(logged, row.max_overlap_ratio);
  }
  EXPECT_GT(logged, 0.5);
  EXPECT_LE(logged, peak["ratio"].get<double>());
}

// Settling is watched like plowing: a pour that goes unstable stops the run there, with
// the watchdog's message, and summary.json says so.
TEST_F(RunCommandTest, AnUnstablePourStopsTheRunBeforeThePlateGoesIn) {
  // An overlap bound no contact can respect: the watchdog stops at its first check.
  const Result r =
      Furrow(Tiny("--set watchdog.max_overlap=1e-6 --set 'watchdog.on_overlap=\"stop\"'"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the bed went unstable while settling"));
  EXPECT_THAT(r.output, HasSubstr("watchdog.max_overlap"));
  EXPECT_EQ(Summary()["status"]["state"], "unstable");
  EXPECT_FALSE(fs::exists(Out() + "/run.h5"));
  if (fs::exists(dir_ / "cache")) {  // the bed's lock file may be there, no bed
    for (const auto& entry : fs::directory_iterator(dir_ / "cache")) {
      EXPECT_NE(entry.path().extension(), ".h5") << "an unsettled bed must not be cached";
    }
  }
}

TEST_F(RunCommandTest, AnInterruptedRunClosesItsFiles) {
  // A long travel so that the run is still plowing when the signal comes.
  ASSERT_EQ(Furrow(Tiny()).code, 0);  // prepares and caches the bed first
  const std::string command = std::string(FURROW_BINARY) + " " +
                              Tiny("--set plate.travel=0.02 --set plate.speed=0.0005", "long");
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command + " > /dev/null 2>&1").c_str(), nullptr);
    _exit(127);
  }
  // Wait until the run has written 20 rows, then ask it to stop. (Waiting for 4,000 bytes
  // instead, a header and about ten rows, left it at ten rows now and then on a busy machine,
  // and the check below failed.)
  const auto rows = [&] {
    std::ifstream csv(Out("long") + "/forces.csv");
    int count = 0;
    for (std::string line; std::getline(csv, line);) count += !line.empty() && line[0] != '#';
    return count - 1;  // the column names
  };
  for (int k = 0; k < 600 && rows() < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(Summary("long")["status"]["state"], "interrupted");
  EXPECT_GT(RunFile::ReadSeries(Out("long") + "/run.h5").size(), 10u);
}

TEST_F(RunCommandTest, RenderFitAndModelReadWhatARunWrote) {
  ASSERT_EQ(Furrow(Tiny()).code, 0);
  const Result render = Furrow("render " + Out() + " --size 640x360 --no-video");
  ASSERT_EQ(render.code, 0) << render.output;
  EXPECT_THAT(render.output, HasSubstr("3 frames"));
  EXPECT_TRUE(fs::exists(Out() + "/render/frames/00003.png"));
  EXPECT_EQ(Furrow("render " + Out("missing")).code, 2);
  // 1 cm of travel is too short a curve to fit phi_d to: said, not invented.
  const Result fit = Furrow("fit " + Out() + " --repose 25");
  EXPECT_NE(fit.code, 0);
  EXPECT_THAT(fit.output, HasSubstr("cannot be fitted"));
  const Result model = Furrow("model --angle 45 --depth 0.08 --phi-d 12 --repose 25 --points 3");
  ASSERT_EQ(model.code, 0) << model.output;
  EXPECT_THAT(model.output, HasSubstr("x_m,h_m,S_m2,theta_deg,F_N,drag_N,lift_N"));
  EXPECT_EQ(Furrow("model --angle 200 --depth 0.08 --phi-d 12 --repose 25").code, 2);
}

}  // namespace
}  // namespace furrow
