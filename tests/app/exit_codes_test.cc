// Every subcommand against the README's table of exit codes, in one place: 0 it did what
// was asked; 1 pictures differ from their golden ones (compare); 2 bad input or an unusable
// path, and nothing written; 3 a run or replay that stopped, what it wrote still readable.
// The longer stories of each code are in the command's own tests (run_command_test.cc,
// study_command_test.cc, full_disk_test.cc for a replay on a full disk, ...).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::Furrow;
using testing_support::ShellResult;

using testing_support::kTiny;
const std::string kLammps = std::string(FURROW_TEST_DATA) + "/lammps";
// Beyond watchdog.max_overlap a run goes on unless told to stop (engine/watchdog.h): the
// soft plate below is then a run that stops.
const std::string kStopOnOverlap = " --set 'watchdog.on_overlap=\"stop\"'";

class ExitCodes : public testing_support::TestFolder {
 protected:
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  // The bed cache inside the test's folder, for the scene commands.
  std::string Cache() const { return " --set 'bed.cache_dir=\"" + Out("cache") + "\"'"; }
  // A finished run of the tiny scene in `name`, with `sets` ("--set k=v ...").
  void Run(const std::string& name, const std::string& sets = "") const {
    const ShellResult r =
        Furrow("run " + kTiny + " -q --threads 1 -o " + Out(name) + Cache() + " " + sets);
    ASSERT_EQ(r.code, 0) << r.output;
  }
  // Nothing but the bed cache (and `kept`) is in the test's folder.
  void ExpectNothingWritten(const std::string& kept = "") const {
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "cache" || name == kept) << entry.path() << " was written on exit 2";
    }
  }
  std::string WriteStudy(const std::string& name, const std::string& rest) const {
    const fs::path path = dir_ / (name + ".toml");
    std::ofstream(path) << "name = \"" << name << "\"\nscene = \"" << kTiny << "\"\nseeds = [1]\n"
                        << rest;
    return path.string();
  }
  // `furrow study` with its bed cache in the test's folder.
  ShellResult Study(const std::string& args) const {
    return Furrow("study " + args, "XDG_CACHE_HOME=" + Out("cache"));
  }
};

TEST_F(ExitCodes, Run) {
  Run("ok");
  EXPECT_TRUE(fs::exists(Out("ok") + "/summary.json"));
  const ShellResult bad =
      Furrow("run " + kTiny + " -q -o " + Out("bad") + " --set plate.sped=0.1" + Cache());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("plate.sped"));
  ExpectNothingWritten("ok");
  // A plate so soft that the plow blows up: the watchdog stops it, its files kept.
  const ShellResult stopped =
      Furrow("run " + kTiny + " -q --threads 1 -o " + Out("soft") +
             " --set plate.stiffness_factor=0.05" + kStopOnOverlap + Cache());
  EXPECT_EQ(stopped.code, 3) << stopped.output;
  EXPECT_TRUE(fs::exists(Out("soft") + "/forces.csv"));
  EXPECT_TRUE(fs::exists(Out("soft") + "/summary.json"));
}

TEST_F(ExitCodes, RunIntoAnUnusablePath) {
  std::ofstream(dir_ / "a_file") << "x";
  const ShellResult r = Furrow("run " + kTiny + " -q -o " + Out("a_file") + "/run" + Cache());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("a_file"));
}

TEST_F(ExitCodes, Check) {
  EXPECT_EQ(Furrow("check " + kTiny).code, 0);
  const ShellResult bad = Furrow("check " + kTiny + " --set plate.angle=200");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("plate.angle"));
  ExpectNothingWritten();
}

TEST_F(ExitCodes, Bench) {
  const std::string cache = "XDG_CACHE_HOME=" + Out("cache");
  const ShellResult ok = Furrow("bench " + kTiny + " --steps 10 --threads 1", cache);
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("grain-steps/s"));
  EXPECT_EQ(Furrow("bench " + kTiny + " --steps 0", cache).code, 2);
  // The scaling table: three copies of the tiny bed side by side (about 390 grains).
  const ShellResult table = Furrow("bench " + kTiny + " --grains 400 --threads 1", cache);
  EXPECT_EQ(table.code, 0) << table.output;
  EXPECT_THAT(table.output, HasSubstr("B/grain"));
  EXPECT_THAT(table.output, ::testing::ContainsRegex("\n +[0-9]+ +3 +[0-9.]+ "));
  // Grains, copies, two speeds, the speed-up, bytes, peak, and how often the lists were rebuilt.
  EXPECT_THAT(table.output,
              ::testing::ContainsRegex("\n +[0-9]+ +3( +[0-9.]+){5} +([0-9]+|none) \\|"));
  EXPECT_THAT(table.output, HasSubstr("steps a rebuild"));
  EXPECT_THAT(table.output, Not(HasSubstr("the master's clock")));
  // On two threads each row has a second: the stages on both, by the master's clock.
  if (std::thread::hardware_concurrency() >= 2) {
    const ShellResult two = Furrow("bench " + kTiny + " --grains 400 --threads 2", cache);
    EXPECT_EQ(two.code, 0) << two.output;
    EXPECT_THAT(two.output, ::testing::ContainsRegex(
                                "all threads, the master's clock: \\|( +[0-9]+\\.[0-9]+){6}\n"));
  }
  const ShellResult too_few = Furrow("bench " + kTiny + " --grains 10", cache);
  EXPECT_EQ(too_few.code, 2) << too_few.output;
  EXPECT_THAT(too_few.output, HasSubstr("--grains"));
  // The tiny scene with a plate so soft that plowing blows up within the warm-up.
  std::ifstream in(kTiny);
  std::string soft((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  soft.replace(soft.find("[plate]\n"), 8, "[plate]\nstiffness_factor = 0.05\n");
  soft += "\n[watchdog]\non_overlap = \"stop\"\n";
  std::ofstream(dir_ / "soft.toml") << soft;
  const ShellResult unstable =
      Furrow("bench " + Out("soft.toml") + " --steps 10 --threads 1", cache);
  EXPECT_EQ(unstable.code, 3) << unstable.output;
}

TEST_F(ExitCodes, RenderAndFit) {
  // The tiny scene widened and plowed for 7 cm, so that a pile forms to fit (as in
  // run_wiring_test.cc).
  Run("run",
      "--set container.width=0.3 --set bed.depth=0.08 --set plate.depth=0.04 --set "
      "plate.travel=0.07 --set output.snapshot_interval=0.01");
  const ShellResult render =
      Furrow("render " + Out("run") + " --no-video --layers grains,walls -o " + Out("frames"));
  EXPECT_EQ(render.code, 0) << render.output;
  const ShellResult fit = Furrow("fit " + Out("run"));
  EXPECT_EQ(fit.code, 0) << fit.output;
  EXPECT_THAT(fit.output, HasSubstr("phi_d"));
  // A folder without a run, a run.h5 that is not HDF5, a layer that does not exist: exit 2.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Furrow("render " + Out("empty") + " -o " + Out("r2")).code, 2);
  EXPECT_EQ(Furrow("fit " + Out("empty") + " --repose 30").code, 2);
  fs::create_directories(dir_ / "fake");
  std::ofstream(dir_ / "fake/run.h5") << "not HDF5";
  EXPECT_EQ(Furrow("render " + Out("fake") + " -o " + Out("r3")).code, 2);
  EXPECT_EQ(Furrow("fit " + Out("fake") + " --repose 30").code, 2);
  EXPECT_EQ(Furrow("render " + Out("run") + " --layers bogus -o " + Out("r4")).code, 2);
  EXPECT_FALSE(fs::exists(Out("r2")));
  EXPECT_FALSE(fs::exists(Out("r3")));
  EXPECT_FALSE(fs::exists(Out("r4")));
  // A run too short for a force curve to fit: the fit could not be made, exit 3.
  Run("short");
  const ShellResult unfit = Furrow("fit " + Out("short") + " --repose 30");
  EXPECT_EQ(unfit.code, 3) << unfit.output;
  EXPECT_THAT(unfit.output, HasSubstr("cannot be fitted"));
}

TEST_F(ExitCodes, Model) {
  const ShellResult ok = Furrow("model --angle 45 --depth 0.08 --phi-d 12 --repose 25");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("drag_N"));
  EXPECT_EQ(Furrow("model --angle 45 --depth 0.08 --phi-d 12 --repose 25 --travel nan").code, 2);
  EXPECT_EQ(Furrow("model --angle 45").code, 2);  // the required parameters missing
}

TEST_F(ExitCodes, Compare) {
  Run("run");
  const ShellResult frames =
      Furrow("render " + Out("run") + " --no-video --layers grains -o " + Out("a"));
  ASSERT_EQ(frames.code, 0) << frames.output;
  fs::copy(Out("a"), Out("b"), fs::copy_options::recursive);
  EXPECT_EQ(Furrow("compare " + Out("a/frames") + " " + Out("b/frames")).code, 0);
  const ShellResult other =
      Furrow("render " + Out("run") + " --no-video --layers grains,walls,text -o " + Out("c"));
  ASSERT_EQ(other.code, 0) << other.output;
  EXPECT_EQ(Furrow("compare " + Out("c/frames") + " " + Out("a/frames")).code, 1);
  EXPECT_EQ(Furrow("compare " + Out("nothing") + " " + Out("a/frames")).code, 2);
}

TEST_F(ExitCodes, StudyAndMerge) {
  const std::string ok = WriteStudy("ok", "");
  const ShellResult r = Study(ok + " -q -o " + Out("S"));
  EXPECT_EQ(r.code, 0) << r.output;
  const ShellResult merged = Furrow("merge " + Out("S") + " -q -o " + Out("M"));
  EXPECT_EQ(merged.code, 0) << merged.output;
  // A bad study file and a folder that is no study: exit 2, nothing written.
  const ShellResult bad =
      Study(WriteStudy("bad", "[axes]\nplate.angle = [45, 200]\n") + " -q -o " + Out("B"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(Out("B")));
  EXPECT_EQ(Furrow("merge " + Out("nothing") + " -q -o " + Out("M2")).code, 2);
  EXPECT_FALSE(fs::exists(Out("M2")));
  // A case whose runs all stop: the study goes on and ends with 3.
  const std::string failing = WriteStudy(
      "failing",
      "[set]\nwatchdog.on_overlap = \"stop\"\n[axes]\nwatchdog.max_overlap = [0.5, 1e-6]\n");
  EXPECT_EQ(Study(failing + " -q -o " + Out("F")).code, 3);
}

TEST_F(ExitCodes, Report) {
  ASSERT_EQ(Study(WriteStudy("ok", "") + " -q -o " + Out("S")).code, 0);
  const ShellResult ok = Furrow("report " + Out("S") + " -q -o " + Out("R"));
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(fs::exists(Out("R") + "/report.html"));
  // A folder that is no study, and a report folder inside a file: exit 2, nothing written.
  EXPECT_EQ(Furrow("report " + Out("nothing") + " -q -o " + Out("R2")).code, 2);
  EXPECT_FALSE(fs::exists(Out("R2")));
  std::ofstream(Out("file")) << "x";
  EXPECT_EQ(Furrow("report " + Out("S") + " -q -o " + Out("file") + "/R").code, 2);
  // A complete run whose summary cannot be read: the report stops with 3.
  std::ofstream(Out("S") + "/runs/case-000/seed-0001/summary.json") << "{ cut short";
  const ShellResult broken = Furrow("report " + Out("S") + " -q -o " + Out("R3"));
  EXPECT_EQ(broken.code, 3) << broken.output;
  EXPECT_THAT(broken.output, HasSubstr("summary.json"));
}

TEST_F(ExitCodes, Bed) {
  const ShellResult ok = Furrow("bed " + kTiny + " -q" + Cache());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(Furrow("bed " + kTiny + " -q --set bed.cache=false").code, 2);
  // A bed that cannot settle within its time: said, not cached, exit 3.
  const ShellResult unsettled = Furrow("bed " + kTiny + " -q" + Cache() +
                                       " --set bed.settle_kinetic_energy=1e-300 --set "
                                       "bed.settle_time_max=0.6");
  EXPECT_EQ(unsettled.code, 3) << unsettled.output;
  EXPECT_THAT(unsettled.output, HasSubstr("not cached"));
}

TEST_F(ExitCodes, LammpsBridge) {
  const ShellResult exported =
      Furrow("export-lammps " + kLammps + "/tiny_scene.toml -q -o " + Out("deck") + Cache());
  EXPECT_EQ(exported.code, 0) << exported.output;
  EXPECT_EQ(Furrow("export-lammps " + kTiny + " -q -o " + Out("deck2") +
                   " --set contact.damping_mass='\"average\"'" + Cache())
                .code,
            2);
  const ShellResult imported =
      Furrow("import-lammps " + kLammps + "/tiny -q -o " + Out("imported"));
  EXPECT_EQ(imported.code, 0) << imported.output;
  EXPECT_EQ(Furrow("import-lammps " + Out("nothing") + " -q -o " + Out("imported2")).code, 2);
  EXPECT_FALSE(fs::exists(Out("imported2")));
}

}  // namespace
}  // namespace furrow
