// Several processes preparing the same bed at once (a study's beds, a Slurm array): one settles
// it, the others wait and read it, and the cache never holds a broken file.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/bed_cache.h"
#include "app/scene_file.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class StudyBedLockTest : public testing_support::TestFolder {
 protected:
};

// In a child process: whether the lock file can be locked right now (exit 0) or not (exit 1).
bool OtherProcessCanLock(const std::string& path) {
  const pid_t child = ::fork();
  if (child == 0) {
    const int fd = ::open(path.c_str(), O_RDWR);
    const bool locked = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::_exit(locked ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

TEST_F(StudyBedLockTest, TheLockIsExclusiveAcrossProcessesAndEndsWithItsHolder) {
  const std::string cache = (dir_ / "cache").string();
  {
    const BedCacheLock lock(cache, "0123456789abcdef");
    ASSERT_TRUE(lock.held());
    EXPECT_TRUE(fs::exists(BedCacheLockPath(cache, "0123456789abcdef")));
    EXPECT_FALSE(OtherProcessCanLock(BedCacheLockPath(cache, "0123456789abcdef")));
    // Another bed's lock is another file.
    const BedCacheLock other(cache, "fedcba9876543210");
    EXPECT_TRUE(other.held());
  }
  EXPECT_TRUE(OtherProcessCanLock(BedCacheLockPath(cache, "0123456789abcdef")));
}

TEST_F(StudyBedLockTest, ConcurrentProcessesSettleTheBedOnceAndReadIt) {
  // Four `furrow bed` processes of one scene and seed at once, the cache in the test's folder.
  const std::string tiny = std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml";
  const std::string cache = (dir_ / "cache").string();
  constexpr int kProcesses = 4;
  std::string script;
  for (int k = 0; k < kProcesses; ++k) {
    script += std::string(FURROW_BINARY) + " bed " + tiny + " --seed 11 --set 'bed.cache_dir=\"" +
              cache + "\"' > " + (dir_ / ("out" + std::to_string(k))).string() + " 2>&1 & ";
  }
  script += "wait";
  ASSERT_EQ(std::system(script.c_str()), 0);
  int settled = 0, from_cache = 0;
  for (int k = 0; k < kProcesses; ++k) {
    std::ifstream in(dir_ / ("out" + std::to_string(k)));
    std::stringstream text;
    text << in.rdbuf();
    const std::string out = text.str();
    EXPECT_THAT(out, HasSubstr("bed ")) << out;
    EXPECT_THAT(out, Not(HasSubstr("error"))) << out;
    if (out.find("settled now") != std::string::npos) ++settled;
    if (out.find("from the cache") != std::string::npos) ++from_cache;
  }
  EXPECT_EQ(settled, 1);
  EXPECT_EQ(from_cache, kProcesses - 1);
  // The cache holds the bed and its lock, nothing half-written.
  int beds = 0;
  for (const auto& entry : fs::directory_iterator(cache)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    if (entry.path().extension() == ".h5") ++beds;
  }
  EXPECT_EQ(beds, 1);
  SceneLoad load = LoadSceneFile(tiny, {"seed=11", "bed.cache_dir=\"" + cache + "\""});
  ASSERT_TRUE(load.scene);
  std::ostringstream warnings;
  const std::optional<PreparedBed> bed = LoadCachedBed(cache, BedCacheKey(*load.scene), warnings);
  ASSERT_TRUE(bed.has_value()) << warnings.str();
  EXPECT_GT(bed->grains.x.size(), 100u);
  EXPECT_EQ(warnings.str(), "");
}

}  // namespace
}  // namespace furrow
