// Study files: what a good one gives, and every problem of a bad one at its line and column.
#include "app/study_file.h"
#include "app/study_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Joined(const std::vector<SceneIssue>& issues) {
  std::string out;
  for (const SceneIssue& issue : issues) out += issue.Format() + "\n";
  return out;
}

// Study files in a temporary folder, next to a copy of the tiny scene as base.scene.
class StudyFileTest : public testing_support::TestFolder {
 protected:
  void SetUp() override {
    TestFolder::SetUp();
    fs::create_directories(dir_ / "scenes");
    fs::copy_file(std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml", dir_ / "scenes/base.toml");
  }
  // Parses `text` as dir/study.toml.
  StudyLoad Parse(const std::string& text) const {
    return ParseStudyText(text, (dir_ / "study.toml").string());
  }
  // The errors of `text`, with the study file's path shortened to "study.toml".
  std::string Errors(const std::string& text) const {
    const StudyLoad load = Parse(text);
    EXPECT_FALSE(load.spec.has_value());
    std::string out = Joined(load.errors);
    const std::string path = (dir_ / "study.toml").string();
    for (size_t at; (at = out.find(path)) != std::string::npos;)
      out.replace(at, path.size(), "study.toml");
    return out;
  }
};

constexpr char kGood[] = R"(name = "trial"
scene = "scenes/base.toml"
seeds = { from = 3, to = 6 }
bin_width = 0.001

[set]
plate.travel = 0.008
threads = 1

[axes]
plate.speed = [0.10, 0.2]
plate.angle = [30, 45.0, 60]
render.size = [[640, 360], [1280, 720]]
)";

TEST_F(StudyFileTest, AGoodFileGivesItsParts) {
  const StudyLoad load = Parse(kGood);
  ASSERT_TRUE(load.spec.has_value()) << Joined(load.errors);
  const StudySpec& s = *load.spec;
  EXPECT_EQ(s.name, "trial");
  EXPECT_EQ(s.scene, "scenes/base.toml");
  EXPECT_EQ(s.scene_path, (dir_ / "scenes/base.toml").string());
  EXPECT_THAT(s.scene_text, HasSubstr("name = \"tiny\""));
  EXPECT_EQ(s.seeds, (std::vector<uint64_t>{3, 4, 5, 6}));
  EXPECT_EQ(s.bin_width, 0.001);
  ASSERT_EQ(s.set.size(), 2u);
  EXPECT_EQ(s.set[0].key, "plate.travel");
  EXPECT_EQ(s.set[0].value.text, "0.008");
  EXPECT_EQ(s.set[0].value.line, 7);
  EXPECT_EQ(s.set[0].value.column, 16);
  EXPECT_EQ(s.set[1].key, "threads");
  // The axes in the file's order, their values as written ("0.10" stays "0.10").
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.axes[0].key, "plate.speed");
  EXPECT_EQ(s.axes[1].key, "plate.angle");
  EXPECT_EQ(s.axes[2].key, "render.size");
  ASSERT_EQ(s.axes[0].values.size(), 2u);
  EXPECT_EQ(s.axes[0].values[0].text, "0.10");
  EXPECT_TRUE(s.axes[0].values[0].as_written);
  EXPECT_EQ(s.axes[1].values[1].text, "45.0");
  EXPECT_EQ(s.axes[2].values[1].text, "[1280, 720]");
  EXPECT_EQ(s.axes[1].values[2].line, 12);
  EXPECT_EQ(s.axes[1].values[2].column, 26);
}

TEST_F(StudyFileTest, SeedsAsAListKeepTheirOrderAndTheBinWidthHasADefault) {
  const StudyLoad load = Parse("name = \"x\"\nscene = \"scenes/base.toml\"\nseeds = [7, 2, 0]\n");
  ASSERT_TRUE(load.spec.has_value()) << Joined(load.errors);
  EXPECT_EQ(load.spec->seeds, (std::vector<uint64_t>{7, 2, 0}));
  EXPECT_EQ(load.spec->bin_width, kDefaultStudyBinWidth);
  EXPECT_TRUE(load.spec->axes.empty());
}

TEST_F(StudyFileTest, UnknownKeysGetADidYouMeanAtTheirPosition) {
  const std::string errors = Errors(R"(nmae = "x"
scene = "scenes/base.toml"
seeds = [1]
[axes]
plate.angel = [30, 60]
plat.speed = [0.1]
[sets]
)");
  EXPECT_THAT(errors, HasSubstr("study.toml:1:1: nmae: unknown key; did you mean 'name'?"));
  EXPECT_THAT(errors, HasSubstr("study.toml:5:7: axes.plate.angel: unknown scene key; did you "
                                "mean 'angle'? allowed keys of [plate]: angle, depth"));
  EXPECT_THAT(errors, HasSubstr("study.toml:6:1: axes.plat: not a scene key; did you mean "
                                "'plate'?"));
  EXPECT_THAT(errors, HasSubstr("study.toml:7:2: sets: unknown table; did you mean 'set'?"));
  // And the missing name, once.
  EXPECT_THAT(errors, HasSubstr("study.toml:1:1: name: missing required value"));
}

TEST_F(StudyFileTest, EveryProblemIsReportedAtOnceInFileOrder) {
  const std::string errors = Errors(R"(name = "a b"
scene = "scenes/none.toml"
seeds = [1, 2, 1, -4]
bin_width = 0
[set]
seed = 3
plate.angle = 45
[axes]
plate.angle = [30, 30.0]
plate.speed = 0.1
plate.depth = []
name = ["x"]
)");
  EXPECT_THAT(errors, HasSubstr("study.toml:1:8: name: \"a b\" is not allowed"));
  EXPECT_THAT(errors, HasSubstr("study.toml:2:9: scene: cannot open the base scene"));
  EXPECT_THAT(errors, HasSubstr("none.toml: No such file or directory"));
  EXPECT_THAT(errors, HasSubstr("study.toml:3:16: seeds: seed 1 is listed twice"));
  EXPECT_THAT(errors, HasSubstr("study.toml:3:19: seeds: expected an integer >= 0, got the "
                                "integer -4"));
  EXPECT_THAT(errors, HasSubstr("study.toml:4:13: bin_width: 0 is out of range; allowed: "
                                "bin_width > 0 m"));
  EXPECT_THAT(errors, HasSubstr("study.toml:6:1: set.seed: the seeds come from the study's seeds"));
  EXPECT_THAT(errors, HasSubstr("study.toml:9:20: axes.plate.angle: 30.0 is listed twice (also "
                                "at 9:16)"));
  EXPECT_THAT(errors, HasSubstr("study.toml:10:15: axes.plate.speed: expected a non-empty array "
                                "of the values to take"));
  EXPECT_THAT(errors, HasSubstr("study.toml:11:15: axes.plate.depth: expected a non-empty array"));
  EXPECT_THAT(errors, HasSubstr("study.toml:12:1: axes.name: each run is named by the study"));
  // In the order of the file: line 1 comes first, line 12 last.
  EXPECT_LT(errors.find("study.toml:1:8"), errors.find("study.toml:12:1"));
}

TEST_F(StudyFileTest, AKeyIsEitherSetOrAnAxis) {
  const std::string errors = Errors(R"(name = "x"
scene = "scenes/base.toml"
seeds = [1]
[set]
plate.angle = 45
[axes]
plate.angle = [30, 60]
)");
  EXPECT_THAT(errors, HasSubstr("study.toml:7:7: axes.plate.angle: also given in [set] (line 5)"));
}

TEST_F(StudyFileTest, SeedRangesAreChecked) {
  EXPECT_THAT(Errors("name = \"x\"\nscene = \"scenes/base.toml\"\nseeds = { from = 5, to = 2 }\n"),
              HasSubstr("study.toml:3:9: seeds: from = 5 is above to = 2; allowed: from <= to"));
  EXPECT_THAT(Errors("name = \"x\"\nscene = \"scenes/base.toml\"\nseeds = { form = 1, to = 2 }\n"),
              HasSubstr("study.toml:3:11: seeds.form: unknown key; did you mean 'from'?"));
  EXPECT_THAT(Errors("name = \"x\"\nscene = \"scenes/base.toml\"\nseeds = []\n"),
              HasSubstr("study.toml:3:9: seeds: no seeds"));
  EXPECT_THAT(Errors("name = \"x\"\nscene = \"scenes/base.toml\"\nseeds = 4\n"),
              HasSubstr("study.toml:3:9: seeds: expected seeds = [1, 2, 3] or seeds = { from = "
                        "1, to = 50 }, got the integer 4"));
}

TEST_F(StudyFileTest, ATomlSyntaxErrorHasItsLine) {
  EXPECT_THAT(Errors("name = \"x\"\nseeds = [1,\n"), HasSubstr("study.toml:2:13:"));
  EXPECT_THAT(Errors("name = \"x\"\nseeds = [1,\n"), HasSubstr("TOML syntax error"));
}

TEST_F(StudyFileTest, AMissingStudyFileIsAnErrorNotACrash) {
  const StudyLoad load = LoadStudyFile((dir_ / "nope.toml").string());
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_THAT(load.errors[0].Format(), HasSubstr("nope.toml:1:1: cannot open the study file"));
}

TEST(StudyFilesShipped, TheShippedStudiesLoadAndPlan) {
  // Every study file shipped, and every scene each one generates, checks clean.
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(FURROW_SOURCE_DIR) + "/scenes/studies")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    const StudyLoad load = LoadStudyFile(entry.path().string());
    ASSERT_TRUE(load.spec.has_value()) << entry.path() << "\n" << Joined(load.errors);
    const StudyPlanResult plan = PlanStudy(*load.spec);
    EXPECT_TRUE(plan.plan.has_value()) << entry.path() << "\n" << Joined(plan.errors);
  }
  EXPECT_GE(count, 11);  // paper, small and the nine tradeoff studies
}

}  // namespace
}  // namespace furrow
