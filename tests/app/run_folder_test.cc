// The folder a run writes (issue 8, items 12 and 13): a scene's name made safe for a path,
// and a folder that holds a run replaced only on request, furrow's files only.
#include "app/run_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(RunFolderTest, SafeFileNamesStayOnePathComponent) {
  EXPECT_EQ(SafeFileName("A60_V0.10"), "A60_V0.10");
  EXPECT_EQ(SafeFileName("a\nb"), "a_b");
  EXPECT_EQ(SafeFileName("../../x"), "_._.._x");
  EXPECT_EQ(SafeFileName(".."), "_.");
  EXPECT_EQ(SafeFileName(".hidden"), "_hidden");
  EXPECT_EQ(SafeFileName("a/b\\c d\te"), "a_b_c_d_e");
  EXPECT_EQ(SafeFileName(""), "unnamed");
  EXPECT_EQ(SafeFileName("ünïcødé"), "ünïcødé");
  EXPECT_EQ(SafeFileName(std::string("a\0b", 3)), "a_b");
  // At most 100 bytes, never half a UTF-8 character.
  const std::string long_name = SafeFileName(std::string(99, 'x') + "é");
  EXPECT_EQ(long_name, std::string(99, 'x'));
  EXPECT_LE(SafeFileName(std::string(5000, 'x')).size(), 100u);
}

class RunFolderFiles : public testing_support::TestFolder {
 protected:
};

TEST_F(RunFolderFiles, AFolderWithARunIsRefusedUnlessForced) {
  bool created = false;
  const std::string out = (dir_ / "run").string();
  EXPECT_EQ(PrepareRunFolder(out, "x", false, &created), out);
  EXPECT_TRUE(created);
  std::ofstream(out + "/scene.toml") << "mine";
  EXPECT_FALSE(HoldsRun(out)) << "a folder with other files is not a run's";
  EXPECT_NO_THROW(PrepareRunFolder(out, "x", false, &created));
  EXPECT_FALSE(created);
  std::ofstream(out + "/summary.json") << "{}";
  fs::create_directories(out + "/frames");
  std::ofstream(out + "/.run.h5.tmp.123.0") << "";
  EXPECT_TRUE(HoldsRun(out));
  try {
    PrepareRunFolder(out, "x", false, &created);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds a run already"));
  }
  EXPECT_NO_THROW(PrepareRunFolder(out, "x", true, &created));
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  EXPECT_FALSE(fs::exists(out + "/frames"));
  EXPECT_FALSE(fs::exists(out + "/.run.h5.tmp.123.0"));
  EXPECT_TRUE(fs::exists(out + "/scene.toml"));
}

TEST_F(RunFolderFiles, TheDefaultFolderIsUnderOut) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  bool created = false;
  const std::string out = PrepareRunFolder("", "../../escape", false, &created);
  fs::current_path(cwd);
  EXPECT_EQ(out, "out/_._.._escape");
  EXPECT_TRUE(fs::is_directory(dir_ / out));
}

TEST_F(RunFolderFiles, AFileWhereTheFolderShouldBeIsBadInput) {
  std::ofstream(dir_ / "file") << "x";
  bool created = false;
  EXPECT_THROW(PrepareRunFolder((dir_ / "file").string(), "x", false, &created), InputError);
  EXPECT_THROW(PrepareRunFolder("/proc/x", "x", false, &created), InputError);
}

}  // namespace
}  // namespace furrow
