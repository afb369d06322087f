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

#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kData = std::string(FURROW_TEST_DATA) + "/lammps";

using testing_support::Furrow;
using Result = testing_support::ShellResult;

using testing_support::ReadText;

class LammpsCommandTest : public testing_support::TestFolder {
 protected:
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(LammpsCommandTest, ExportWritesTheDeckAndARunStartsFromItsBed) {
  const Result e = Furrow("export-lammps " + kData + "/tiny_scene.toml -q -o " + Out("lammps"));
  ASSERT_EQ(e.code, 0) << e.output;
  for (const char* f :
       {"in.furrow", "bed.data", "plate.lmp", "scene.toml", "export.json", "README"}) {
    EXPECT_TRUE(fs::exists(Out("lammps") + "/" + f)) << f;
  }
  EXPECT_THAT(ReadText(Out("lammps") + "/in.furrow"), HasSubstr("pair_style      granular"));
  EXPECT_THAT(ReadText(Out("lammps") + "/README"), HasSubstr("contact.stiffness"));
  // furrow starts from the same bed.
  const Result r = Furrow("run " + kData + "/tiny_scene.toml -q -o " + Out("run") +
                          " --set bed.file=" + Out("lammps") + "/bed.data");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string summary = ReadText(Out("run") + "/summary.json");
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
