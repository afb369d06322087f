// `furrow study` and `furrow merge` end to end, through the furrow binary, on the tiny scene:
// the folder and the ensemble, shards merged = the unsharded study bit for bit, a killed study
// resumed, a failed run recorded, bad input refused.
#include "app/study_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "app/run_file.h"
#include "app/study_folder.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using testing_support::kTiny;

using testing_support::Furrow;
using Result = testing_support::ShellResult;

using testing_support::ReadText;

// Every run folder under folder/runs that holds a run.hash, as "case-000/seed-0001".
std::vector<std::string> FinishedRuns(const fs::path& folder) {
  std::vector<std::string> runs;
  if (!fs::exists(folder / "runs")) return runs;
  for (const auto& entry : fs::recursive_directory_iterator(folder / "runs")) {
    if (entry.path().filename() == "run.hash") {
      runs.push_back(fs::relative(entry.path().parent_path(), folder / "runs").string());
    }
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

// The study.csv rows (without '#' lines and the header), split into fields.
std::vector<std::vector<std::string>> CsvRows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(ReadText(path));
  std::string line;
  bool header = true;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> fields;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) fields.push_back(cell);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

class StudyCommandTest : public testing_support::TestFolder {
 protected:
  void SetUp() override {
    TestFolder::SetUp();
    // A private bed cache: the runs find it through $XDG_CACHE_HOME.
    ::setenv("XDG_CACHE_HOME", (dir_ / "cache").c_str(), 1);
  }
  // Writes a study of the tiny scene: the given seeds and the rest of the file.
  std::string WriteStudy(const std::string& name, const std::string& seeds,
                         const std::string& rest) const {
    const fs::path path = dir_ / (name + ".toml");
    std::ofstream(path) << "name = \"" << name << "\"\nscene = \"" << kTiny
                        << "\"\nseeds = " << seeds << "\n"
                        << rest;
    return path.string();
  }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(StudyCommandTest, TradeoffRunsTheStudyAndWritesTheTableTheCsvAndTheChart) {
  const std::string small = std::string(FURROW_SOURCE_DIR) + "/scenes/studies/small.toml";
  const Result r = Furrow("tradeoff " + small + " -o " + Out("T") + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path t = Out("T");
  EXPECT_TRUE(fs::exists(t / "small" / "study.h5"));  // the study ran into its own folder
  const std::string md = ReadText(t / "tradeoff.md");
  EXPECT_THAT(md, HasSubstr("### small: plate.angle"));
  EXPECT_THAT(md, HasSubstr("| 45 (ref) | 2 |"));
  EXPECT_THAT(md, HasSubstr("![error against cost](tradeoff.png)"));
  // Two cases x (drag, lift), after the header; the reference's error is zero.
  const auto rows = CsvRows(t / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][2], "45");
  EXPECT_EQ(rows[0][13], "drag");
  EXPECT_EQ(rows[0][15], "0");
  EXPECT_EQ(rows[2][2], "60");
  EXPECT_NE(rows[2][15], "0");
  EXPECT_GT(fs::file_size(t / "tradeoff.png"), 1000u);
  // A rerun keeps the runs.
  const Result again = Furrow("tradeoff " + small + " -o " + Out("T") + " --jobs 2");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("(4 kept from before)"));
  // Cases that all run the same runs (here: the log's interval) give tables, and no chart.
  const Result same = Furrow(
      "tradeoff " + WriteStudy("same", "[1]", "[axes]\noutput.log_interval = [1e-3, 2e-3]\n") +
      " -o " + Out("S"));
  ASSERT_EQ(same.code, 0) << same.output;
  EXPECT_THAT(ReadText(fs::path(Out("S")) / "tradeoff.md"), HasSubstr("No chart: no knob here"));
  EXPECT_FALSE(fs::exists(fs::path(Out("S")) / "tradeoff.png"));
  // A study file with an error runs nothing.
  const Result bad = Furrow("tradeoff " + WriteStudy("bad", "[1]", "[axes]\nplate.angel = [1]\n") +
                            " -o " + Out("U"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(Out("U")));
}

TEST(ThreadsPerRun, RunsSideBySideShareTheCores) {
  EXPECT_EQ(ThreadsPerRun(2, 2, 2), 1);  // two runs of two threads on two cores: one each
  EXPECT_EQ(ThreadsPerRun(2, 1, 2), 2);  // one run: the scene's two
  EXPECT_EQ(ThreadsPerRun(8, 3, 4), 2);
  EXPECT_EQ(ThreadsPerRun(8, 2, 1), 1);  // never more than the scene asks
  EXPECT_EQ(ThreadsPerRun(2, 4, 1), 1);  // more runs than cores: still one thread each
}

TEST_F(StudyCommandTest, TheSmallStudyRunsEveryRunAndWritesTheEnsemble) {
  const std::string small = std::string(FURROW_SOURCE_DIR) + "/scenes/studies/small.toml";
  const Result r = Furrow("study " + small + " -o " + Out("A") + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("study small: 4 of 4 runs complete (0 kept from before), 0 failed"));
  EXPECT_THAT(r.output, HasSubstr("runs 4/4"));
  const fs::path a = Out("A");
  EXPECT_EQ(ReadText(a / "study.toml"), ReadText(small));
  EXPECT_EQ(FinishedRuns(a),
            (std::vector<std::string>{"case-000/seed-0001", "case-000/seed-0002",
                                      "case-001/seed-0001", "case-001/seed-0002"}));
  std::map<std::string, double> whole_drag;
  for (const std::string& run : FinishedRuns(a)) {
    const fs::path folder = a / "runs" / run;
    for (const char* file : {"scene.toml", "log.txt", "run.h5", "forces.csv", "summary.json"}) {
      EXPECT_TRUE(fs::exists(folder / file)) << run << "/" << file;
    }
    // The run ran the scene in its folder.
    EXPECT_THAT(ReadText(folder / "scene.toml"), HasSubstr("seed = " + run.substr(run.size() - 1)));
    const nlohmann::json summary = nlohmann::json::parse(ReadText(folder / "summary.json"));
    EXPECT_EQ(summary["status"]["state"], "complete");
    // The scene's one thread (ThreadsPerRun caps a scene that asks more).
    EXPECT_EQ(summary["extra"]["threads"]["run"].get<int>(), 1);
    whole_drag[run] = summary["whole_travel"]["mean_drag_N_per_m"].get<double>();
  }
  // study.csv: per case, 5 curve bins (2 mm), 4 windows and the whole travel.
  const auto rows = CsvRows(a / "study.csv");
  ASSERT_EQ(rows.size(), 2u * (5 + 4 + 1));
  const auto& whole = rows[9];  // case 0, whole travel
  EXPECT_EQ(whole[0], "0");
  EXPECT_EQ(whole[2], "45");  // plate.angle as the study writes it
  EXPECT_EQ(whole[3], "whole");
  EXPECT_EQ(whole[8], "2");  // runs complete
  // The mean of the two runs' own whole-travel means, to the bit.
  EXPECT_EQ(std::stod(whole[9]),
            (whole_drag["case-000/seed-0001"] + whole_drag["case-000/seed-0002"]) / 2);
  EXPECT_NEAR(std::stod(whole[10]),
              std::abs(whole_drag["case-000/seed-0001"] - whole_drag["case-000/seed-0002"]) / 2,
              1e-12 * std::abs(whole_drag["case-000/seed-0001"]));
  // study.h5 names the runs it averaged.
  EXPECT_THAT(ReadText(a / "study.h5"), HasSubstr("runs/case-001/seed-0002"));
  EXPECT_THAT(ReadText(a / "study.h5"), HasSubstr("furrow study ensemble 1"));
}

TEST_F(StudyCommandTest, ShardsMergeIntoTheUnshardedStudyBitForBit) {
  const std::string study = WriteStudy("sharded", "[1, 2]", "[axes]\nplate.angle = [45, 60]\n");
  ASSERT_EQ(Furrow("study " + study + " -q -o " + Out("A")).code, 0);
  // Three shards of four runs: blocks [0, 1), [1, 2), [2, 4) in the order (seed, case).
  for (int k = 0; k < 3; ++k) {
    const Result r = Furrow("study " + study + " -q --jobs 1 --shard " + std::to_string(k) +
                            "/3 -o " + Out("B" + std::to_string(k)));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("furrow merge"));
    EXPECT_FALSE(fs::exists(Out("B" + std::to_string(k)) + "/study.h5"));  // a part: no ensemble
  }
  EXPECT_EQ(FinishedRuns(Out("B0")), (std::vector<std::string>{"case-000/seed-0001"}));
  EXPECT_EQ(FinishedRuns(Out("B1")), (std::vector<std::string>{"case-001/seed-0001"}));
  EXPECT_EQ(FinishedRuns(Out("B2")),
            (std::vector<std::string>{"case-000/seed-0002", "case-001/seed-0002"}));
  const Result merged =
      Furrow("merge " + Out("B0") + " " + Out("B1") + " " + Out("B2") + " -o " + Out("M"));
  ASSERT_EQ(merged.code, 0) << merged.output;
  EXPECT_EQ(FinishedRuns(Out("M")), FinishedRuns(Out("A")));
  EXPECT_EQ(ReadText(Out("M") + "/study.csv"), ReadText(Out("A") + "/study.csv"));
  // Every dataset and attribute of study.h5 the same, but the runs' wall times.
  const std::string h5diff = "h5diff -r --exclude-path /runs/wall_time_s " + Out("A") +
                             "/study.h5 " + Out("M") + "/study.h5 > " + Out("h5diff.txt");
  EXPECT_EQ(std::system(h5diff.c_str()), 0) << ReadText(Out("h5diff.txt"));
  // The order of the folders does not matter.
  ASSERT_EQ(
      Furrow("merge " + Out("B2") + " " + Out("B0") + " " + Out("B1") + " -q -o " + Out("M2")).code,
      0);
  EXPECT_EQ(ReadText(Out("M2") + "/study.csv"), ReadText(Out("A") + "/study.csv"));
}

TEST_F(StudyCommandTest, MergeRefusesOtherStudiesAndSaysWhatIsMissing) {
  const std::string one = WriteStudy("one", "[1, 2]", "");
  const std::string other = WriteStudy("one_more", "[1, 2]", "[set]\nplate.travel = 0.008\n");
  ASSERT_EQ(Furrow("study " + one + " -q --shard 0/2 -o " + Out("one0")).code, 0);
  ASSERT_EQ(Furrow("study " + other + " -q --shard 1/2 -o " + Out("other1")).code, 0);
  const Result mixed = Furrow("merge " + Out("one0") + " " + Out("other1") + " -o " + Out("M"));
  EXPECT_EQ(mixed.code, 2) << mixed.output;
  EXPECT_THAT(mixed.output, HasSubstr("refusing to merge different studies"));
  EXPECT_FALSE(fs::exists(Out("M")));
  const Result part = Furrow("merge " + Out("one0") + " -o " + Out("M"));
  EXPECT_EQ(part.code, 3) << part.output;
  EXPECT_THAT(part.output, HasSubstr("missing: runs/case-000/seed-0002"));
  EXPECT_FALSE(fs::exists(Out("M") + "/study.h5"));
  const Result not_a_study = Furrow("merge " + dir_.string() + " -o " + Out("N"));
  EXPECT_EQ(not_a_study.code, 2);
  EXPECT_THAT(not_a_study.output, HasSubstr("is not a study folder"));
}

TEST_F(StudyCommandTest, AKilledStudyResumesWithoutRedoingFinishedRuns) {
  const std::string study =
      WriteStudy("resumed", "{ from = 1, to = 3 }", "[axes]\nplate.angle = [45, 60]\n");
  const fs::path out = Out("R");
  const pid_t study_pid = ::fork();
  if (study_pid == 0) {
    const std::string log = Out("first.txt");
    if (!std::freopen(log.c_str(), "w", stderr)) ::_exit(127);
    ::execl(FURROW_BINARY, FURROW_BINARY, "study", study.c_str(), "-o", out.c_str(), "--jobs", "1",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGTERM to the study as soon as its first run is finished.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (FinishedRuns(out).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(FinishedRuns(out).empty()) << "no run finished in 60 s";
  ::kill(study_pid, SIGTERM);
  int status = 0;
  ::waitpid(study_pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << ReadText(Out("first.txt"));
  EXPECT_THAT(ReadText(Out("first.txt")), HasSubstr("the same command resumes it"));
  const std::vector<std::string> finished = FinishedRuns(out);
  ASSERT_GE(finished.size(), 1u);
  ASSERT_LT(finished.size(), 6u) << "the study ended before it was killed";
  EXPECT_FALSE(fs::exists(out / "study.h5"));
  // What the stopped runs wrote can be read.
  for (const auto& entry : fs::recursive_directory_iterator(out / "runs")) {
    if (entry.path().filename() == "run.h5") {
      EXPECT_NO_THROW(RunFile::ReadSeries(entry.path().string())) << entry.path();
    }
  }
  std::map<std::string, fs::file_time_type> written;
  for (const std::string& run : finished) {
    written[run] = fs::last_write_time(out / "runs" / run / "run.h5");
  }

  const Result resumed = Furrow("study " + study + " -o " + out.string() + " --jobs 1");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("6 of 6 runs complete (" + std::to_string(finished.size()) +
                                        " kept from before)"));
  EXPECT_EQ(FinishedRuns(out).size(), 6u);
  for (const auto& [run, time] : written) {
    EXPECT_EQ(fs::last_write_time(out / "runs" / run / "run.h5"), time) << run << " was redone";
  }
  EXPECT_TRUE(fs::exists(out / "study.h5"));
  // A run whose folder holds another scene is redone.
  std::ofstream(out / "runs" / finished.front() / "scene.toml", std::ios::app) << "# edited\n";
  const Result again = Furrow("study " + study + " -o " + out.string() + " -q");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("6 of 6 runs complete (5 kept from before)"));
}

TEST_F(StudyCommandTest, AFailedRunIsRecordedAndTheStudyGoesOn) {
  // An overlap bound no contact respects: the watchdog stops every run of case 1 at once.
  const std::string study = WriteStudy(
      "failing", "[1]",
      "[set]\nwatchdog.on_overlap = \"stop\"\n[axes]\nwatchdog.max_overlap = [0.5, 1e-6]\n");
  const Result r = Furrow("study " + study + " -o " + Out("F"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("failed: runs/case-001/seed-0001 (watchdog.max_overlap=1e-6, "
                                  "seed 1): unstable:"));
  EXPECT_THAT(r.output, HasSubstr("1 of 2 runs complete"));
  // Every run ended, so the ensemble is there, with case 1's run marked.
  ASSERT_TRUE(fs::exists(Out("F") + "/study.h5"));
  const auto rows = CsvRows(Out("F") + "/study.csv");
  ASSERT_EQ(rows.size(), 2u * 10);
  EXPECT_EQ(rows[0][8], "1");   // case 0: one run complete
  EXPECT_EQ(rows[10][8], "0");  // case 1: none
  EXPECT_EQ(rows[10][9], "");   // no mean
  EXPECT_THAT(ReadText(Out("F") + "/study.h5"), HasSubstr("unstable"));
}

TEST_F(StudyCommandTest, ABadStudyFileRunsAndWritesNothing) {
  const std::string study =
      WriteStudy("bad", "[1]", "[axes]\nplate.angle = [45, 200]\nplate.sped = [0.1]\n");
  const Result r = Furrow("study " + study + " -o " + Out("X"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.toml:6:7: axes.plate.sped: unknown scene key; did you "
                                  "mean 'speed'?"));
  EXPECT_FALSE(fs::exists(Out("X")));
  const std::string values = WriteStudy("values", "[1]", "[axes]\nplate.angle = [45, 200]\n");
  const Result v = Furrow("study " + values + " -o " + Out("X"));
  EXPECT_EQ(v.code, 2);
  EXPECT_THAT(v.output, HasSubstr("values.toml:5:20: axes.plate.angle: 200 is out of range"));
  EXPECT_THAT(v.output, HasSubstr("(case-001: plate.angle=200)"));
  EXPECT_FALSE(fs::exists(Out("X")));
  EXPECT_EQ(Furrow("study " + values + " --shard 2/2").code, 2);
}

TEST_F(StudyCommandTest, AFolderThatHoldsSomethingElseIsRefused) {
  const std::string study = WriteStudy("mine", "[1]", "");
  fs::create_directories(Out("busy"));
  std::ofstream(Out("busy") + "/notes.txt") << "mine\n";
  const Result r = Furrow("study " + study + " -o " + Out("busy"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("holds no study"));
  EXPECT_THAT(r.output, Not(HasSubstr("runs 1/1")));
}

TEST_F(StudyCommandTest, TwoStudiesNeverWriteOneFolderAtOnce) {
  const std::string study = WriteStudy("locked", "[1]", "");
  const StudyFolderLock busy(Out("L"));  // as a study writing the folder would hold it
  ASSERT_TRUE(busy.held());
  const Result r = Furrow("study " + study + " -o " + Out("L"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("another furrow study or merge is writing"));
  EXPECT_FALSE(fs::exists(Out("L") + "/study.json"));
}

}  // namespace
}  // namespace furrow
