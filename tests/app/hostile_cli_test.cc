// The command line against a hostile user (issue 8): each test is one item of the issue,
// run through the furrow binary on the tiny scene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/force_csv.h"
#include "app/run_file.h"
#include "tests/app/furrow_binary.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using binary_test::BinaryResult;
using binary_test::RunFurrow;
using ::testing::HasSubstr;
using ::testing::Not;

using testing_support::kTiny;

using testing_support::ReadText;

class HostileCliTest : public testing_support::TestFolder {
 protected:
  std::string Out(const std::string& name = "run") const { return (dir_ / name).string(); }
  std::string Cache() const { return "bed.cache_dir=\"" + (dir_ / "cache").string() + "\""; }
  // `furrow run` of the tiny scene, 2 mm of travel, into Out(out), with --set overrides.
  BinaryResult Run(const std::vector<std::string>& sets, const std::string& out = "run",
                   std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {
        "run", kTiny, "-q", "-o", Out(out), "--set", Cache(), "--set", "plate.travel=0.002"};
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    return RunFurrow(args);
  }
};

// Issue 3: thread counts beyond a sane bound are refused; more than the cores is not slow.
TEST_F(HostileCliTest, ThreadCountsAreBoundedAndCappedAtTheCores) {
  const BinaryResult flag = RunFurrow({"run", kTiny, "-q", "-o", Out(), "--threads", "100000"});
  EXPECT_EQ(flag.code, 2) << flag.output;
  EXPECT_THAT(flag.output, HasSubstr("--threads"));
  EXPECT_FALSE(fs::exists(Out()));
  const BinaryResult key = Run({"threads=100000"});
  EXPECT_EQ(key.code, 2) << key.output;
  EXPECT_THAT(key.output, HasSubstr("--set:1:9: threads: 100000 is out of range"));
  // 256 threads on this machine's few cores: run on the cores, said so, done quickly.
  const BinaryResult many = Run({}, "run", {"--threads", "256"});
  EXPECT_EQ(many.code, 0) << many.output;
  EXPECT_THAT(many.output, HasSubstr("256 threads asked for; running on 1"));
}

// Issue 11: a seed beyond what a scene file can hold is refused, not clamped.
TEST_F(HostileCliTest, ASeedBeyondInt64IsRefused) {
  const BinaryResult r = Run({}, "run", {"--seed", "99999999999999999999"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--seed 99999999999999999999: expected an integer from 0 to "
                                  "9223372036854775807"));
  EXPECT_FALSE(fs::exists(Out()));
  EXPECT_EQ(Run({}, "run", {"--seed", "-3"}).code, 2);
}

// Issue 11: an unstable run says when, counting time as forces.csv does (from the plate's
// start), and where the plate was.
TEST_F(HostileCliTest, AnInstabilityIsTimedAsTheForceLogIs) {
  const BinaryResult r =
      Run({"plate.stiffness_factor=0.05", "plate.travel=0.01", "watchdog.on_overlap=\"stop\""});
  ASSERT_EQ(r.code, 3) << r.output;
  std::smatch m;
  const std::regex when(R"(unstable at step (\d+) \(t = ([0-9.e+-]+) s, x = ([0-9.e+-]+) m)");
  ASSERT_TRUE(std::regex_search(r.output, m, when)) << r.output;
  const double t = std::stod(m[2]);
  const std::vector<ForceLogRow> rows = ForceCsv::Read(Out() + "/forces.csv");
  ASSERT_FALSE(rows.empty());
  // The plate moved for t: the last row logged comes before, within a log interval.
  EXPECT_GE(t, rows.back().time);
  EXPECT_LT(t, rows.back().time + 2e-3);
  EXPECT_LT(t, 1.0) << "counted from the plate's start, not from the settling";
}

// Issue 11: furrow render and fit on a file that is not a run's: bad input.
TEST_F(HostileCliTest, RenderAndFitOnAFileThatIsNotARunAreBadInput) {
  ASSERT_EQ(Run({}).code, 0);
  const std::string h5 = ReadText(Out() + "/run.h5");
  const auto folder_with = [&](const std::string& name, const std::string& bytes) {
    fs::create_directories(dir_ / name);
    std::ofstream(dir_ / name / "run.h5", std::ios::binary) << bytes;
    return Out(name);
  };
  const std::string empty = folder_with("empty", "");
  const std::string text = folder_with("text", "this is not HDF5\n");
  const std::string cut = folder_with("cut", h5.substr(0, h5.size() / 2));
  for (const auto& [folder, why] : {std::pair{empty, "empty, not a furrow run file"},
                                    std::pair{text, "not an HDF5 file, so not a furrow run file"},
                                    std::pair{cut, "truncated or damaged"}}) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"render", folder, "-o", Out("render_out")},
          std::vector<std::string>{"fit", folder}}) {
      const std::string& command = args[0];
      const BinaryResult r = RunFurrow(args);
      EXPECT_EQ(r.code, 2) << command << " " << folder << "\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr(why)) << command << " " << folder;
    }
  }
  EXPECT_FALSE(fs::exists(Out("render_out")));
}

// Issues 11 and 15: render's layers and size are checked, and a bad one is bad input.
TEST_F(HostileCliTest, RenderRefusesBadLayersAndSizes) {
  ASSERT_EQ(Run({}).code, 0);
  const std::vector<std::vector<std::string>> bad = {
      {"--layers", "bogus"},     {"--layers", "grains,grains"},
      {"--size", "1920x1080x5"}, {"--size", "99999999999999999999x1080"},
      {"--size", "641x360"},     {"-o", "/proc/x"}};
  for (const std::vector<std::string>& options : bad) {
    std::vector<std::string> args = {"render", Out(), "--no-video"};
    args.insert(args.end(), options.begin(), options.end());
    const BinaryResult r = RunFurrow(args);
    EXPECT_EQ(r.code, 2) << options[1] << "\n" << r.output;
    EXPECT_THAT(r.output, Not(HasSubstr("-1x"))) << options[1];
  }
  const BinaryResult huge =
      RunFurrow({"render", Out(), "--no-video", "--size", "99999999999999999999x1080"});
  EXPECT_THAT(huge.output, HasSubstr("width 99999999999999999999 is out of range"));
  EXPECT_FALSE(fs::exists(Out() + "/render"));
}

// Issue 11: the README's own `furrow model` example says where the wedge locks and prints
// no NaN rows; a NaN option is bad input.
TEST_F(HostileCliTest, ModelSaysWhereTheWedgeLocksAndRefusesNaN) {
  const BinaryResult r =
      RunFurrow({"model", "--angle", "45", "--depth", "0.08", "--phi-d", "12", "--repose", "25"});
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the wedge locks at x = 1e-3 .. "));
  EXPECT_THAT(r.output, Not(HasSubstr("nan")));
  EXPECT_THAT(r.output, HasSubstr("\n0.1,"));  // the rows where it slides are all there
  for (const char* option : {"--travel", "--depth", "--angle"}) {
    std::vector<std::string> args = {"model",   "--angle", "45",       "--depth", "0.08",
                                     "--phi-d", "12",      "--repose", "25"};
    args.push_back(option);
    args.push_back("nan");
    EXPECT_EQ(RunFurrow(args).code, 2) << option;
  }
}

// Issue 12: a scene name is made safe for the folder and the CSV header.
TEST_F(HostileCliTest, TheSceneNameCannotEscapeOutNorBreakTheCsv) {
  const BinaryResult newline = RunFurrow({"run", kTiny, "-q", "--set", "name=\"a\\nb\"", "--set",
                                          Cache(), "--set", "plate.travel=0.002"},
                                         300, {}, dir_.string());
  ASSERT_EQ(newline.code, 0) << newline.output;
  ASSERT_TRUE(fs::exists(dir_ / "out" / "a_b" / "forces.csv"));
  const std::string csv = ReadText(dir_ / "out" / "a_b" / "forces.csv");
  EXPECT_THAT(csv, HasSubstr("# scene: a b\n"));
  EXPECT_NO_THROW(ForceCsv::Read((dir_ / "out" / "a_b" / "forces.csv").string()));
  // No -o: out/<name> stays inside out/, whatever the name says.
  fs::create_directories(dir_ / "deep" / "er");
  const BinaryResult escape = RunFurrow({"run", kTiny, "-q", "--set", "name=\"../../escape\"",
                                         "--set", Cache(), "--set", "plate.travel=0.002"},
                                        300, {}, (dir_ / "deep" / "er").string());
  ASSERT_EQ(escape.code, 0) << escape.output;
  EXPECT_FALSE(fs::exists(dir_ / "escape"));
  EXPECT_FALSE(fs::exists(dir_ / "deep" / "escape"));
  bool inside = false;
  for (const auto& entry : fs::directory_iterator(dir_ / "deep" / "er" / "out")) {
    inside = inside || fs::exists(entry.path() / "summary.json");
  }
  EXPECT_TRUE(inside);
}

// Issue 13: -o at a folder that holds a run is refused; --force clears what furrow wrote.
TEST_F(HostileCliTest, AnExistingRunFolderIsReplacedOnlyWithForce) {
  ASSERT_EQ(Run({}).code, 0);
  // Stale outputs of an earlier, rendered run, and a file of the user's.
  fs::create_directories(Out() + "/frames");
  std::ofstream(Out() + "/frames/00099.png") << "stale";
  std::ofstream(Out() + "/fig8_inertial_number.png") << "stale";
  std::ofstream(Out() + "/notes.txt") << "mine";
  const std::string summary = ReadText(Out() + "/summary.json");
  const BinaryResult refused = Run({"seed=5"});
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("holds a run already"));
  EXPECT_THAT(refused.output, HasSubstr("--force"));
  EXPECT_EQ(ReadText(Out() + "/summary.json"), summary) << "the earlier run is untouched";
  const BinaryResult forced = Run({"seed=5"}, "run", {"--force"});
  ASSERT_EQ(forced.code, 0) << forced.output;
  EXPECT_FALSE(fs::exists(Out() + "/frames"));
  EXPECT_FALSE(fs::exists(Out() + "/fig8_inertial_number.png"));
  EXPECT_TRUE(fs::exists(Out() + "/notes.txt")) << "not furrow's: kept";
  EXPECT_NE(ReadText(Out() + "/summary.json"), summary);
}

// Issue 14: the t = 0 row is logged once, also when the relaxation's last step is logged.
TEST_F(HostileCliTest, TheRowAtTheStartOfThePlowIsLoggedOnce) {
  // 192 relaxation steps: 12 log intervals of 16 steps, the last one at the plate's start.
  const BinaryResult r = Run({"plate.relax_steps=192"});
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<ForceLogRow> rows = ForceCsv::Read(Out() + "/forces.csv");
  int at_zero = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    at_zero += rows[k].time == 0.0;
    if (k > 0) {
      EXPECT_LT(rows[k - 1].step, rows[k].step) << "row " << k;
    }
  }
  EXPECT_EQ(at_zero, 1);
  EXPECT_EQ(RunFile::ReadSeries(Out() + "/run.h5").size(), rows.size());
}

// Issue 8: a bed that ran out of bed.settle_time_max is said, whatever -q, and not cached.
TEST_F(HostileCliTest, AnUnsettledBedIsSaidAndNotCached) {
  const BinaryResult r = Run({"bed.settle_kinetic_energy=1e-300", "bed.settle_time_max=0.6"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the bed did not settle within bed.settle_time_max = 0.6 s"));
  EXPECT_THAT(r.output, HasSubstr("it is not cached"));
  if (fs::exists(dir_ / "cache")) {
    for (const auto& entry : fs::directory_iterator(dir_ / "cache")) {
      EXPECT_NE(entry.path().extension(), ".h5") << "an unsettled bed must not be cached";
    }
  }
}

// Issue 16: scene files are read with a bound; no device, pipe or huge file is read.
TEST_F(HostileCliTest, CheckReadsOnlyRegularFilesOfAtMostAMegabyte) {
  const BinaryResult zero = RunFurrow({"check", "/dev/zero"}, 20);
  EXPECT_FALSE(zero.timed_out);
  EXPECT_EQ(zero.code, 2);
  EXPECT_THAT(zero.output, HasSubstr("/dev/zero:1:1: is not a regular file"));
  {
    std::ofstream big(dir_ / "big.toml");
    big << "name = \"big\"\n" << std::string(2 << 20, '#') << "\n";
  }
  const BinaryResult big = RunFurrow({"check", (dir_ / "big.toml").string()}, 20);
  EXPECT_EQ(big.code, 2);
  EXPECT_THAT(big.output, HasSubstr("a scene file is at most 1048576 bytes"));
}

// Issue 16: SIGHUP (the terminal closed) stops a run as SIGTERM does: exit 3, files closed.
TEST_F(HostileCliTest, SighupStopsTheRunCleanly) {
  ASSERT_EQ(Run({}).code, 0);  // the bed, settled and cached
  std::vector<std::string> args = {
      "run",   kTiny,   "-q",    "--force",           "-o",    Out("long"),
      "--set", Cache(), "--set", "plate.travel=0.02", "--set", "plate.speed=0.0005"};
  BinaryResult r;
  std::thread runner([&] { r = RunFurrow(args); });
  const std::string csv = Out("long") + "/forces.csv";
  for (int k = 0; k < 400 && !(fs::exists(csv) && fs::file_size(csv) > 4000); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  // The run is the only furrow process of this test whose output folder is "long".
  const std::string pids = "pgrep -f -- '-o " + Out("long") + "'";
  FILE* pipe = popen(pids.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(std::fscanf(pipe, "%d", &pid), 1);
  pclose(pipe);
  ::kill(pid, SIGHUP);
  runner.join();
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_EQ(r.signal, 0);
  const nlohmann::json summary = nlohmann::json::parse(ReadText(Out("long") + "/summary.json"));
  EXPECT_EQ(summary["status"]["state"], "interrupted");
  EXPECT_GT(RunFile::ReadSeries(Out("long") + "/run.h5").size(), 10u);
}

// Issue 16: bench finds its default scene from anywhere, and reports no speed for a bed
// that went unstable.
TEST_F(HostileCliTest, BenchFindsItsSceneAndReportsNoSpeedWhenUnstable) {
  const std::vector<std::string> env = {"XDG_CACHE_HOME=" + (dir_ / "xdg").string()};
  const BinaryResult found = RunFurrow({"bench", "--steps", "10", "--threads", "1"}, 600, env,
                                       fs::temp_directory_path().string());
  EXPECT_EQ(found.code, 0) << found.output;
  EXPECT_THAT(found.output, HasSubstr("grain-steps/s"));
  // The tiny scene with a plate so soft that plowing blows up within the warm-up.
  std::string soft = ReadText(kTiny);
  soft.replace(soft.find("[plate]\n"), 8, "[plate]\nstiffness_factor = 0.05\n");
  soft += "\n[watchdog]\non_overlap = \"stop\"\n";
  std::ofstream(dir_ / "soft.toml") << soft;
  const BinaryResult unstable = RunFurrow(
      {"bench", (dir_ / "soft.toml").string(), "--steps", "10", "--threads", "1"}, 600, env);
  EXPECT_EQ(unstable.code, 3) << unstable.output;
  EXPECT_THAT(unstable.output, HasSubstr("went unstable, no speed is reported"));
  EXPECT_THAT(unstable.output, Not(HasSubstr("grain-steps/s")));
}

}  // namespace
}  // namespace furrow
