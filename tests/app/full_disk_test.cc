// Runs on a disk that fills up (issue 8, items 1, 2 and 15), through the furrow binary: a
// small tmpfs is mounted for each test; where this process may not mount one (not root,
// no CAP_SYS_ADMIN) the tests skip. The unit tests of the writers themselves fail writes
// with a file-size limit instead (force_csv_test.cc, run_file_test.cc).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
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

using testing_support::kTiny;

using testing_support::ReadText;

class FullDiskTest : public testing_support::TestFolder {
 protected:
  void SetUp() override {
    TestFolder::SetUp();
    fs::create_directories(dir_ / "disk");
  }
  void TearDown() override {
    if (mounted_) ::umount2((dir_ / "disk").c_str(), MNT_DETACH);
    TestFolder::TearDown();
  }
  // A tmpfs of `size` ("2m", "600k") at disk/; skips the test when it cannot be mounted.
  bool Mount(const std::string& size) {
    const std::string options = "size=" + size;
    mounted_ = ::mount("tmpfs", (dir_ / "disk").c_str(), "tmpfs", 0, options.c_str()) == 0;
    return mounted_;
  }
  std::string Disk(const std::string& name) const { return (dir_ / "disk" / name).string(); }
  std::string Cache() const { return "bed.cache_dir=\"" + (dir_ / "cache").string() + "\""; }

  BinaryResult Run(const std::string& out, const std::vector<std::string>& sets) const {
    std::vector<std::string> args = {"run", kTiny, "-q", "-o", out, "--set", Cache()};
    for (const std::string& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    return RunFurrow(args);
  }

  // What a run that stopped on the full disk must leave: exit 3 naming the file, a
  // summary marked failed, a force log of whole rows, a readable run.h5.
  void ExpectCleanStop(const BinaryResult& r, const std::string& out, bool hdf5) const {
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_THAT(r.output, HasSubstr(out + "/"));
    EXPECT_THAT(r.output, HasSubstr("No space left on device"));
    const nlohmann::json summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
    EXPECT_EQ(summary["status"]["state"], "failed");
    const std::string csv = ReadText(out + "/forces.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n') << "forces.csv ends mid-row";
    EXPECT_NO_THROW(ForceCsv::Read(out + "/forces.csv"));
    if (hdf5) {
      EXPECT_NO_THROW(CheckRunFile(out + "/run.h5"));
      EXPECT_NO_THROW(RunFile::ReadSeries(out + "/run.h5"));
      EXPECT_NO_THROW(RunFile::SnapshotCount(out + "/run.h5"));
    }
    EXPECT_FALSE(fs::exists(out + "/.furrow-reserve"));
  }

  bool mounted_ = false;
};

// Item 1: run.h5 and forces.csv on a 2 MB disk that the snapshots fill.
TEST_F(FullDiskTest, ARunOnAFullDiskStopsCleanly) {
  if (!Mount("2m")) GTEST_SKIP() << "cannot mount a tmpfs here";
  ASSERT_EQ(Run((dir_ / "warm").string(), {"plate.travel=0.002"}).code, 0);  // the bed
  // The disk fills at a different write each time (a snapshot, the force series, their
  // flush): run.h5 must read back whatever the write was.
  for (const char* snapshots : {"1e-4", "1.3e-4", "1.7e-4"}) {
    SCOPED_TRACE(std::string("snapshot interval ") + snapshots);
    const std::string out = Disk(std::string("run") + snapshots);
    const BinaryResult r =
        Run(out, {"plate.travel=0.03", std::string("output.snapshot_interval=") + snapshots});
    ExpectCleanStop(r, out, true);
    std::error_code ignored;
    fs::remove_all(out, ignored);
  }
}

// Item 1: the force log alone (no run.h5) on a disk too small for it.
TEST_F(FullDiskTest, ACsvOnlyRunOnAFullDiskStopsCleanly) {
  if (!Mount("600k")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const BinaryResult r =
      Run(Disk("run"), {"plate.travel=0.02", "output.hdf5=false", "output.log_interval=6.2e-5"});
  ExpectCleanStop(r, Disk("run"), false);
}

// Item 2: the bed cache on a full disk, the outputs elsewhere: the run is done, and says
// the bed was not cached; no crash at exit.
TEST_F(FullDiskTest, AFullBedCacheIsAWarning) {
  if (!Mount("20k")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const BinaryResult r =
      RunFurrow({"run", kTiny, "-q", "-o", (dir_ / "run").string(), "--set",
                 "bed.cache_dir=\"" + Disk("cache") + "\"", "--set", "plate.travel=0.002"});
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the prepared bed is not cached"));
  EXPECT_TRUE(fs::exists(dir_ / "run" / "summary.json"));
}

// Item 15: a render whose frames cannot be written stops with exit 3.
TEST_F(FullDiskTest, ARenderThatCannotWriteExitsThree) {
  if (!Mount("300k")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const std::string run = (dir_ / "run").string();
  ASSERT_EQ(Run(run, {"plate.travel=0.01"}).code, 0);
  const BinaryResult r =
      RunFurrow({"render", run, "-o", Disk("render"), "--no-video", "--size", "1920x1080"});
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.code, 3) << r.output;
}

}  // namespace
}  // namespace furrow
