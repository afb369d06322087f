// The LAMMPS bridge on the command line: export-lammps writes a deck, a furrow run starts from
// the exported bed (bed.file), and an imported LAMMPS run renders like a furrow run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kData = std::string(FURROW_TEST_DATA) + "/lammps";

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result Furrow(const std::string& args) {
  const std::string command = std::string(FURROW_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class LammpsCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("furrow_lammps_cmd_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(LammpsCommandTest, ExportWritesTheDeckAndARunStartsFromItsBed) {
  const Result e = Furrow("export-lammps " + kData + "/tiny_scene.toml -q -o " + Out("lammps"));
  ASSERT_EQ(e.code, 0) << e.output;
  for (const char* f :
       {"in.furrow", "bed.data", "plate.lmp", "scene.toml", "export.json", "README"}) {
    EXPECT_TRUE(fs::exists(Out("lammps") + "/" + f)) << f;
  }
  EXPECT_THAT(Text(Out("lammps") + "/in.furrow"), HasSubstr("pair_style      granular"));
  EXPECT_THAT(Text(Out("lammps") + "/README"), HasSubstr("contact.stiffness"));
  // furrow starts from the same bed.
  const Result r = Furrow("run " + kData + "/tiny_scene.toml -q -o " + Out("run") +
                          " --set bed.file=" + Out("lammps") + "/bed.data");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string summary = Text(Out("run") + "/summary.json");
  EXPECT_THAT(summary, HasSubstr("bed read from " + Out("lammps") + "/bed.data"));
}

TEST_F(LammpsCommandTest, AnImportedRunRenders) {
  const Result i = Furrow("import-lammps " + kData + "/tiny -q -o " + Out("run"));
  ASSERT_EQ(i.code, 0) << i.output;
  const Result r = Furrow("render " + Out("run") + " --no-video --size 320x180");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 frames"));
}

TEST_F(LammpsCommandTest, BadInputIsExitTwo) {
  const Result i = Furrow("import-lammps " + Out("nothing") + " -o " + Out("run"));
  EXPECT_EQ(i.code, 2);
  EXPECT_THAT(i.output, HasSubstr("export.json: cannot open"));
  const Result e = Furrow("export-lammps " + kData + "/tiny_scene.toml -o " + Out("x") +
                          " --set plate.angle=200");
  EXPECT_EQ(e.code, 2);
  EXPECT_THAT(e.output, HasSubstr("plate.angle"));
  EXPECT_FALSE(fs::exists(Out("x")));
}

}  // namespace
}  // namespace furrow
