#include "app/scene_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "engine/model.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

constexpr double kPi = std::numbers::pi;

std::string BadScene(const std::string& name) {
  return std::string(FURROW_TEST_DATA) + "/bad_scenes/" + name;
}

// All issues formatted, one a line, so one HasSubstr checks message and position.
std::string Joined(const std::vector<SceneIssue>& issues) {
  std::string out;
  for (const SceneIssue& issue : issues) out += issue.Format() + "\n";
  return out;
}

std::string ErrorsOf(const std::string& bad_scene) {
  const SceneLoad load = LoadSceneFile(BadScene(bad_scene));
  EXPECT_FALSE(load.scene.has_value()) << bad_scene << " loaded";
  return Joined(load.errors);
}

const char kMinimal[] = R"(name = "minimal"
[plate]
angle = 60
depth = 0.08
speed = 0.1
)";

TEST(SceneIssueTest, FormatIsFileLineColumnKeyMessage) {
  const SceneIssue issue{"scenes/x.toml", 14, 7, "plate.angle", "180 is out of range", false};
  EXPECT_EQ(issue.Format(), "scenes/x.toml:14:7: plate.angle: 180 is out of range");
  const SceneIssue whole_file{"x.toml", 1, 1, "", "cannot open", false};
  EXPECT_EQ(whole_file.Format(), "x.toml:1:1: cannot open");
}

TEST(SceneFileTest, EverySceneUnderScenesLoadsClean) {
  const std::filesystem::path root = std::filesystem::path(FURROW_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".toml") continue;
    // Study files (scenes/studies/) are not scenes: tests/app/study_file_test.cc loads them.
    if (entry.path().parent_path().filename() == "studies") continue;
    ++count;
    const SceneLoad load = LoadSceneFile(entry.path().string());
    EXPECT_TRUE(load.scene.has_value()) << entry.path();
    EXPECT_TRUE(load.errors.empty()) << Joined(load.errors);
    EXPECT_TRUE(load.warnings.empty()) << Joined(load.warnings);
  }
  EXPECT_GE(count, 11);  // nine paper cases, the vertical plate, the demo
}

TEST(SceneFileTest, ThePapersNineCasesAreThere) {
  const std::filesystem::path paper = std::filesystem::path(FURROW_SOURCE_DIR) / "scenes" / "paper";
  for (const char* angle : {"30", "45", "60"}) {
    for (const char* speed : {"0.02", "0.10", "0.20"}) {
      const std::string name = std::string("A") + angle + "_V" + speed + ".toml";
      const SceneLoad load = LoadSceneFile((paper / name).string());
      ASSERT_TRUE(load.scene.has_value()) << name << "\n" << Joined(load.errors);
      const Scene& s = *load.scene;
      EXPECT_NEAR(s.plate.angle, std::stod(angle) * kPi / 180.0, 1e-15) << name;
      EXPECT_DOUBLE_EQ(s.plate.speed, std::stod(speed)) << name;
      EXPECT_DOUBLE_EQ(s.plate.depth, 0.08);
      EXPECT_DOUBLE_EQ(s.plate.travel, 0.1);
      EXPECT_DOUBLE_EQ(s.time.dt, 6.2e-5);
      EXPECT_DOUBLE_EQ(s.bed.depth, 0.2);
      EXPECT_DOUBLE_EQ(s.grains.mean_radius, 0.005);
      EXPECT_DOUBLE_EQ(s.grains.polydispersity, 0.2);
      EXPECT_DOUBLE_EQ(s.grains.density, 2550.0);
      EXPECT_DOUBLE_EQ(s.contact.normal_stiffness, 1e5);
      EXPECT_DOUBLE_EQ(s.contact.friction, 0.46);
      EXPECT_DOUBLE_EQ(s.output.snapshot_interval, 0.01);
      EXPECT_EQ(s.seed, 1u);
      EXPECT_FALSE(s.render.enabled);
      EXPECT_TRUE(s.analysis.fields.empty());
    }
  }
}

TEST(SceneFileTest, DemoAsksForVideoAndAnalysis) {
  const SceneLoad load = LoadSceneFile(std::string(FURROW_SOURCE_DIR) + "/scenes/demo.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  const Scene& s = *load.scene;
  EXPECT_TRUE(s.render.enabled);
  EXPECT_EQ(s.render.layers,
            (std::vector<std::string>{"grains", "walls", "arrows", "text", "chart"}));
  EXPECT_EQ(s.render.width, 1280);
  EXPECT_EQ(s.render.height, 720);
  EXPECT_DOUBLE_EQ(s.render.frames_per_mm, 0.5);
  EXPECT_EQ(s.render.grain_color, "displacement");
  EXPECT_TRUE(s.render.video);
  EXPECT_EQ(s.analysis.fields, std::vector<std::string>{"inertial_number"});
  EXPECT_TRUE(s.analysis.shear_band && s.analysis.pile && s.analysis.wedge_model && s.analysis.fit);
  EXPECT_FALSE(s.analysis.printed_form);
}

TEST(SceneFileTest, DefaultsFillWhatTheFileLeavesOut) {
  const SceneLoad load = ParseSceneText(kMinimal, "minimal.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  const Scene& s = *load.scene;
  // The documented defaults (scenes/README.md), written out here independently.
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.threads, 1);
  EXPECT_DOUBLE_EQ(s.grains.mean_radius, 0.005);
  EXPECT_DOUBLE_EQ(s.grains.polydispersity, 0.2);
  EXPECT_DOUBLE_EQ(s.grains.density, 2550.0);
  EXPECT_DOUBLE_EQ(s.contact.tangential_damping, 0.5);
  EXPECT_DOUBLE_EQ(s.contact.restitution, 0.5);
  EXPECT_DOUBLE_EQ(s.contact.tangential_stiffness_ratio, 1.0);
  EXPECT_DOUBLE_EQ(s.container.width, 0.6);
  EXPECT_DOUBLE_EQ(s.container.height, 0.3);
  EXPECT_DOUBLE_EQ(s.bed.depth, 0.2);
  EXPECT_DOUBLE_EQ(s.bed.packing_fraction, 0.84);
  EXPECT_DOUBLE_EQ(s.plate.rear_gap, 0.12);
  EXPECT_DOUBLE_EQ(s.plate.height_above_surface, 0.10);
  EXPECT_DOUBLE_EQ(s.plate.travel, 0.1);
  EXPECT_DOUBLE_EQ(s.plate.stiffness_factor, 10.0);
  EXPECT_DOUBLE_EQ(s.plate.friction, 0.0);
  EXPECT_EQ(s.plate.relax_steps, 2000);
  EXPECT_DOUBLE_EQ(s.time.dt, 0.0);  // unset: dt_fraction applies
  EXPECT_DOUBLE_EQ(s.time.dt_fraction, 0.07);
  EXPECT_EQ(s.analysis.grid_nx, 200);
  EXPECT_EQ(s.analysis.grid_ny, 100);
  EXPECT_FALSE(s.render.enabled);
  EXPECT_EQ(s.source_path, "minimal.toml");
  EXPECT_EQ(s.source_text, kMinimal);
  EXPECT_TRUE(load.warnings.empty()) << Joined(load.warnings);
}

TEST(SceneFileTest, AnglesAreDegreesInTheFileRadiansInTheScene) {
  for (double degrees : {30.0, 45.0, 90.0, 120.0}) {
    const std::string text = "name = \"a\"\n[plate]\nangle = " + std::to_string(degrees) +
                             "\ndepth = 0.08\nspeed = 0.1\nrear_gap = 0.05\n";
    const SceneLoad load = ParseSceneText(text, "a.toml");
    ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
    EXPECT_NEAR(load.scene->plate.angle, degrees * kPi / 180.0, 1e-15);
  }
}

TEST(SceneFileTest, IntegersAreAcceptedForNumbers) {
  const std::string text = std::string(kMinimal) + "[contact]\nstiffness = 100000\n";
  const SceneLoad load = ParseSceneText(text, "i.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  EXPECT_DOUBLE_EQ(load.scene->contact.normal_stiffness, 1e5);
}

TEST(SceneFileTest, OverridesApplyOverTheFile) {
  const SceneLoad load = ParseSceneText(
      kMinimal, "o.toml",
      {"plate.angle=45", "seed=7", "render.enabled=true", "analysis.fields=[\"inertial_number\"]",
       "name=trial", "render.size=[640, 360]"});
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  const Scene& s = *load.scene;
  EXPECT_NEAR(s.plate.angle, kPi / 4.0, 1e-15);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_TRUE(s.render.enabled);
  EXPECT_EQ(s.analysis.fields, std::vector<std::string>{"inertial_number"});
  EXPECT_EQ(s.name, "trial");  // a bare word is a string
  EXPECT_EQ(s.render.width, 640);
  EXPECT_EQ(s.render.height, 360);
  // Untouched keys of the overridden table keep the file's values.
  EXPECT_DOUBLE_EQ(s.plate.depth, 0.08);
  EXPECT_THAT(s.source_text, StartsWith(kMinimal));
  EXPECT_THAT(s.source_text, HasSubstr("# Overrides applied on the command line (--set):\n"
                                       "#   plate.angle=45\n#   seed=7\n"));
}

TEST(SceneFileTest, OverridingTheTimeStepReplacesTheOtherForm) {
  const std::string text = std::string(kMinimal) + "[time]\ndt = 6.2e-5\n";
  const SceneLoad load = ParseSceneText(text, "t.toml", {"time.dt_fraction=0.1"});
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  EXPECT_DOUBLE_EQ(load.scene->time.dt, 0.0);
  EXPECT_DOUBLE_EQ(load.scene->time.dt_fraction, 0.1);
}

TEST(SceneFileTest, BadOverridesPointAtTheirColumn) {
  const SceneLoad load =
      ParseSceneText(kMinimal, "o.toml",
                     {"plate.angel=45", "plate.depth=[1,", "noequals", "seed=abc", "threads=0"});
  EXPECT_FALSE(load.scene.has_value());
  const std::string errors = Joined(load.errors);
  EXPECT_THAT(errors, HasSubstr("--set:1:7: plate.angel: unknown key; did you mean 'angle'?"));
  EXPECT_THAT(errors, HasSubstr("--set:1:16: plate.depth: Error while parsing array"));
  EXPECT_THAT(errors, HasSubstr("--set:1:1: noequals: no '=' in \"noequals\"; expected "
                                "key=value"));
  EXPECT_THAT(errors, HasSubstr("--set:1:6: seed: expected an integer, got the string \"abc\""));
  EXPECT_THAT(errors,
              HasSubstr("--set:1:9: threads: 0 is out of range; allowed: 1 <= threads <= 256"));
  EXPECT_EQ(load.errors.size(), 5u) << errors;
}

TEST(SceneFileTest, OverrideCanBreakAGoodFile) {
  const SceneLoad load = ParseSceneText(kMinimal, "o.toml", {"plate.angle=180"});
  EXPECT_FALSE(load.scene.has_value());
  EXPECT_THAT(Joined(load.errors),
              HasSubstr("--set:1:13: plate.angle: 180 is out of range; allowed: 0 < angle < 180 "
                        "degrees"));
}

TEST(BadSceneTest, UnknownKeySuggestsTheClosest) {
  const std::string errors = ErrorsOf("unknown_key.toml");
  EXPECT_THAT(errors, HasSubstr("unknown_key.toml:5:1: plate.angel: unknown key; did you mean "
                                "'angle'? allowed keys: angle, depth, speed, travel,"));
  // And the angle it was meant to be is missing.
  EXPECT_THAT(errors, HasSubstr("unknown_key.toml:4:1: plate.angle: missing required value"));
}

TEST(BadSceneTest, UnknownTable) {
  EXPECT_THAT(ErrorsOf("unknown_table.toml"),
              HasSubstr("unknown_table.toml:4:2: plates: unknown table; did you mean 'plate'? "
                        "allowed tables: grains, contact, container, bed, plate, time,"));
}

TEST(BadSceneTest, WrongTypes) {
  const std::string errors = ErrorsOf("wrong_type.toml");
  EXPECT_THAT(errors, HasSubstr("wrong_type.toml:6:10: grains.radius: expected a number (m), "
                                "got the string \"small\""));
  EXPECT_THAT(errors, HasSubstr("wrong_type.toml:3:11: threads: expected an integer, got the "
                                "number 2.0"));
}

TEST(BadSceneTest, MissingRequiredValue) {
  EXPECT_THAT(ErrorsOf("missing_required.toml"),
              HasSubstr("missing_required.toml:4:1: plate.speed: missing required value in "
                        "[plate]; give a number (m/s), speed > 0 m/s"));
}

TEST(BadSceneTest, NegativeRadius) {
  EXPECT_THAT(ErrorsOf("negative_radius.toml"),
              HasSubstr("negative_radius.toml:5:10: grains.radius: -0.005 is out of range; "
                        "allowed: 1e-5 <= radius <= 1 m"));
}

TEST(BadSceneTest, PolydispersityOfOne) {
  EXPECT_THAT(ErrorsOf("polydispersity_one.toml"),
              HasSubstr("polydispersity_one.toml:5:18: grains.polydispersity: 1.0 is out of "
                        "range; allowed: 0 <= polydispersity < 1"));
}

TEST(BadSceneTest, AngleZero) {
  EXPECT_THAT(ErrorsOf("angle_zero.toml"),
              HasSubstr("angle_zero.toml:5:9: plate.angle: 0 is out of range; allowed: "
                        "0 < angle < 180 degrees"));
}

TEST(BadSceneTest, Angle180) {
  EXPECT_THAT(ErrorsOf("angle_180.toml"),
              HasSubstr("angle_180.toml:5:9: plate.angle: 180 is out of range; allowed: "
                        "0 < angle < 180 degrees"));
}

TEST(BadSceneTest, PlateDeeperThanTheBed) {
  const std::string errors = ErrorsOf("plate_deeper_than_bed.toml");
  EXPECT_THAT(errors, HasSubstr("plate_deeper_than_bed.toml:9:9: plate.depth: plate deeper "
                                "than the bed: Z = 0.25 m but the bed is 0.2 m deep"));
  // The wedge check would only repeat the same problem.
  EXPECT_THAT(errors, Not(HasSubstr("far wall")));
}

TEST(BadSceneTest, PlateOutsideTheBox) {
  // Blamed on the angle: at the default angle the plate fits (the rear gap is the default).
  EXPECT_THAT(ErrorsOf("plate_outside_box.toml"),
              HasSubstr("plate_outside_box.toml:5:9: plate.angle: plate outside the box: "
                        "at the start it spans x = 0.12 .. 1.12 m"));
}

TEST(BadSceneTest, PlateBehindTheLeftWall) {
  EXPECT_THAT(ErrorsOf("plate_behind_left_wall.toml"),
              HasSubstr("plate_behind_left_wall.toml:8:12: plate.rear_gap: -0.02 is out of "
                        "range; allowed: rear_gap >= 0 m (a negative gap puts the plate behind "
                        "the left wall, outside the box)"));
}

TEST(BadSceneTest, PlateTopAboveTheBox) {
  EXPECT_THAT(ErrorsOf("plate_top_above_box.toml"),
              HasSubstr("plate_top_above_box.toml:8:24: plate.height_above_surface: plate "
                        "outside the box: its top edge would be at y = 0.35 m"));
}

TEST(BadSceneTest, TravelIntoTheFarWall) {
  // Vertical plate 4 mm thick from x = 0.12 m (its edge's centre at 0.122 m), travel
  // 0.3 m: lower edge at 0.422 m, the wedge (Z / tan 32.65 deg = 0.125 m) reaches
  // 0.547 m > 0.6 - 10 d = 0.5 m.
  const std::string errors = ErrorsOf("travel_into_wall.toml");
  EXPECT_THAT(errors, HasSubstr("travel_into_wall.toml:8:10: plate.travel: travel into the far "
                                "wall: at the end of travel the plate's lower edge is at "
                                "x = 0.422 m and its passive wedge reaches the surface 0.125 m"));
  EXPECT_THAT(errors, HasSubstr("shorten plate.travel to at most 0.253 m"));
}

TEST(BadSceneTest, TimeStepAboveTheStableRange) {
  // t_c = 2 sqrt(m_min / (10 K_n)) / pi, m_min = 2550 pi (0.004 m)^2 = 0.128 kg:
  // 2.28e-4 s, and 8e-4 s is 3.51 t_c.
  EXPECT_THAT(ErrorsOf("dt_unstable.toml"),
              HasSubstr("dt_unstable.toml:10:6: time.dt: 8e-4 s is 3.51 t_c (t_c = 2.28e-4 s "
                        "from the lightest grain and the plate's stiffness); the stable range "
                        "is dt <= 0.5 t_c"));
}

TEST(BadSceneTest, TimeStepWarnedAboveAThirdOfTheCriticalStep) {
  const std::string text = std::string(kMinimal) + "[time]\ndt_fraction = 0.4\n";
  const SceneLoad load = ParseSceneText(text, "w.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  EXPECT_THAT(Joined(load.warnings),
              HasSubstr("w.toml:7:15: time.dt_fraction: 0.4 t_c (t_c = 2.28e-4 s"));
  EXPECT_TRUE(load.warnings[0].is_warning);
}

TEST(BadSceneTest, AWindowLongerThanTheSnapshotIntervalIsWarned) {
  const std::string text = std::string(kMinimal) + "[analysis]\nwindow = 3\n";
  const SceneLoad load = ParseSceneText(text, "w.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  ASSERT_EQ(load.warnings.size(), 1u) << Joined(load.warnings);
  EXPECT_THAT(Joined(load.warnings),
              HasSubstr("w.toml:7:10: analysis.window: analysis.window spans 0.03 m of plate "
                        "travel, more than output.snapshot_interval (0.01 m)"));
  // The compiled window stops at the next snapshot: 0.01 m at 0.1 m/s.
  EXPECT_DOUBLE_EQ(CompileModel(*load.scene).analysis.time_window, 0.1);
  // By default, one mean grain diameter of travel, and no warning.
  const SceneLoad quiet = ParseSceneText(kMinimal, "q.toml");
  ASSERT_TRUE(quiet.scene.has_value());
  EXPECT_TRUE(quiet.warnings.empty()) << Joined(quiet.warnings);
  EXPECT_DOUBLE_EQ(CompileModel(*quiet.scene).analysis.time_window, 0.01 / 0.1);
}

TEST(BadSceneTest, BothTimeStepForms) {
  EXPECT_THAT(ErrorsOf("dt_and_fraction.toml"),
              HasSubstr("dt_and_fraction.toml:11:15: time.dt_fraction: both time.dt and "
                        "time.dt_fraction are given; give one"));
}

TEST(BadSceneTest, MalformedToml) {
  const SceneLoad load = LoadSceneFile(BadScene("malformed.toml"));
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_THAT(load.errors[0].Format(),
              HasSubstr("malformed.toml:6:1: TOML syntax error: Error while parsing value"));
}

TEST(BadSceneTest, MissingFile) {
  const SceneLoad load = LoadSceneFile(BadScene("no_such_scene.toml"));
  EXPECT_FALSE(load.scene.has_value());
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_THAT(load.errors[0].Format(),
              HasSubstr("no_such_scene.toml:1:1: cannot open the scene file: No such file"));
}

TEST(BadSceneTest, OddRenderSize) {
  EXPECT_THAT(ErrorsOf("odd_render_size.toml"),
              HasSubstr("odd_render_size.toml:11:9: render.size: width 1281 is odd; video "
                        "(H.264, yuv420p) needs even sizes"));
}

TEST(BadSceneTest, UnknownChoices) {
  const std::string errors = ErrorsOf("bad_choice.toml");
  EXPECT_THAT(errors, HasSubstr("bad_choice.toml:5:10: analysis.kernel: \"hertz\" is not "
                                "allowed; allowed values: gaussian, lucy"));
  EXPECT_THAT(errors, HasSubstr("bad_choice.toml:13:21: render.layers: \"grain\" is not "
                                "allowed; did you mean \"grains\"?"));
  EXPECT_THAT(errors, HasSubstr("bad_choice.toml:13:39: render.layers: \"walls\" is listed "
                                "twice"));
}

// A choice without an implementation is not accepted: there is one contact law, so the
// scene has no key to choose it.
TEST(BadSceneTest, ContactLawIsNotAKey) {
  const SceneLoad load =
      ParseSceneText(std::string(kMinimal) + "[contact]\nlaw = \"linear\"\n", "law.toml");
  EXPECT_THAT(Joined(load.errors), HasSubstr("contact.law: unknown key"));
}

TEST(BadSceneTest, EveryErrorInAFileIsReported) {
  const SceneLoad load = LoadSceneFile(BadScene("several_errors.toml"));
  EXPECT_FALSE(load.scene.has_value());
  const std::string errors = Joined(load.errors);
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:2:8: name: must not be empty"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:3:8: seed: -1 is out of range"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:6:10: grains.radius: 0 is out of range"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:7:11: grains.density: expected a number"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:9:1: plate.angle: missing required value"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:10:1: plate.angel: unknown key"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:12:9: plate.speed: -0.1 is out of range"));
  EXPECT_THAT(errors, HasSubstr("several_errors.toml:14:2: colours: unknown table"));
  EXPECT_EQ(load.errors.size(), 8u) << errors;
  // Reported in reading order.
  for (size_t i = 1; i < load.errors.size(); ++i) {
    EXPECT_LE(load.errors[i - 1].line, load.errors[i].line);
  }
}

TEST(BadSceneTest, AtLeastFourteenBadScenesAndEachFails) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(FURROW_TEST_DATA) + "/bad_scenes")) {
    if (entry.path().extension() != ".toml") continue;
    // Study files (scenes/studies/) are not scenes: tests/app/study_file_test.cc loads them.
    if (entry.path().parent_path().filename() == "studies") continue;
    ++count;
    const SceneLoad load = LoadSceneFile(entry.path().string());
    EXPECT_FALSE(load.scene.has_value()) << entry.path();
    EXPECT_FALSE(load.errors.empty()) << entry.path();
  }
  EXPECT_GE(count, 14);
}

TEST(BadSceneTest, GrainCountWarnings) {
  // Coarse grains in a shallow, wide bed (wide so the 10 d far-wall clearance fits):
  // 0.84 * 2 m * 0.1 m / (pi (0.03 m)^2 (1 + 0.2^2 / 3)) = 58.6 grains.
  const std::string coarse = R"(name = "few"
[grains]
radius = 0.03
[container]
width = 2.0
[bed]
depth = 0.1
[plate]
angle = 60
depth = 0.05
speed = 0.1
)";
  const SceneLoad few = ParseSceneText(coarse, "few.toml");
  ASSERT_TRUE(few.scene.has_value()) << Joined(few.errors);
  EXPECT_THAT(Joined(few.warnings),
              HasSubstr("few.toml:3:10: grains.radius: the bed holds only about 59 grains"));

  // Grains this small settle at a lower kinetic energy than the default's.
  const SceneLoad many = ParseSceneText(
      std::string(kMinimal) + "[grains]\nradius = 0.0001\n[bed]\nsettle_kinetic_energy = 1e-10\n",
      "many.toml");
  ASSERT_TRUE(many.scene.has_value()) << Joined(many.errors);
  EXPECT_THAT(Joined(many.warnings), HasSubstr("many.toml:7:10: grains.radius: the bed holds "
                                               "about 3.17e6 grains (more than 1e6)"));
}

TEST(BadSceneTest, KeyAboveItsTableHeader) {
  const SceneLoad load = ParseSceneText(
      "name = \"k\"\nangle = 60\n[plate]\ndepth = 0.08\n"
      "speed = 0.1\n",
      "k.toml");
  EXPECT_THAT(Joined(load.errors),
              HasSubstr("k.toml:2:1: angle: unknown key; allowed keys: name, seed, threads, quality "
                        "and the tables grains,"));
  EXPECT_THAT(Joined(load.errors),
              HasSubstr("(angle is a key of [plate]; is it under the wrong table?)"));
}

TEST(BadSceneTest, TableGivenAsAValueIsOneError) {
  const SceneLoad load = ParseSceneText("name = \"t\"\nplate = 5\n", "t.toml");
  ASSERT_EQ(load.errors.size(), 1u) << Joined(load.errors);
  EXPECT_THAT(load.errors[0].Format(),
              HasSubstr("t.toml:2:9: plate: expected a table ([plate] with keys angle, depth,"));
}

TEST(BadSceneTest, PairElementsMustBeIntegers) {
  const SceneLoad load =
      ParseSceneText(std::string(kMinimal) + "[analysis]\ngrid = [200.5, 1]\n", "g.toml");
  const std::string errors = Joined(load.errors);
  EXPECT_THAT(errors, HasSubstr("g.toml:7:9: analysis.grid: expected an integer nx, got the "
                                "number 200.5"));
  EXPECT_THAT(errors, HasSubstr("g.toml:7:16: analysis.grid: ny 1 is out of range; allowed: "
                                "2 <= nx <= 2000, 2 <= ny <= 2000"));
}

TEST(BadSceneTest, PlateCloseToTheLeftWallIsWarned) {
  const SceneLoad load = ParseSceneText(std::string(kMinimal) + "rear_gap = 0.05\n", "r.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  EXPECT_THAT(Joined(load.warnings),
              HasSubstr("r.toml:6:12: plate.rear_gap: the plate starts 0.05 m from the left "
                        "wall, closer than 10 grain diameters (0.1 m)"));
}

TEST(BadSceneTest, BulldozerBladeNeedsRoomBehindIt) {
  // At A = 120 deg the upper edge is the rearmost point: with the default rear gap the
  // lower edge starts at 0.12 + 0.18 / tan(60 deg) = 0.224 m and fits.
  const std::string text = "name = \"blade\"\n[plate]\nangle = 120\ndepth = 0.08\nspeed = 0.1\n";
  const SceneLoad load = ParseSceneText(text, "blade.toml");
  EXPECT_TRUE(load.scene.has_value()) << Joined(load.errors);
}

// Issue 8 (items 4, 5, 7, 9, 10, 11): values the schema used to accept, or blamed on
// another key, refused at their own key, line and column, with numbers of a few digits.
TEST(BadSceneTest, HostileValuesAreRefusedAtTheirKey) {
  struct Case {
    const char* table;
    const char* line;   // written as the 7th line of the file
    const char* where;  // "7:C: key"
    const char* what;   // in the message
  };
  const Case cases[] = {
      {"plate", "speed = 9223372036854775807", "7:9: plate.speed", "9.22e18 m/s"},
      {"plate", "speed = 1e-308", "7:9: plate.speed", "steps of dt"},
      {"time", "dt = 1e-308", "7:6: time.dt", "steps of the pour's dt"},
      {"output", "log_interval = 1e308", "7:16: output.log_interval", "longer than the plow"},
      {"container", "width = 1e308", "7:9: container.width", "out of range"},
      {"plate", "thickness = 1e20", "7:13: plate.thickness", "no length"},
      {"bed", "settle_kinetic_energy = 1e308", "7:25: bed.settle_kinetic_energy",
       "grains still falling would count as settled"},
      {"bed", "settle_time_max = 1e-308", "7:19: bed.settle_time_max", "need to land"},
      {"contact", "tangential_stiffness_ratio = 1e-5", "7:30: contact.tangential_stiffness_ratio",
       "energy appeared"},
      {"analysis", "kernel_cutoff = 0.5", "7:17: analysis.kernel_cutoff", "1 <= kernel_cutoff"},
      {"render", "video_fps = 0.4", "7:13: render.video_fps", "1 <= video_fps <= 240"},
      {"grains", "radius = 1e308", "7:10: grains.radius", "1e-5 <= radius <= 1 m"},
      {"grains", "density = 1e308", "7:11: grains.density", "10 <= density"},
      {"contact", "friction = 1e308", "7:12: contact.friction", "0 <= friction <= 10"},
      {"contact", "friction = 8", "7:12: contact.friction", "travel into the far wall"},
      {"contact", "stiffness = 1e3", "7:13: contact.stiffness", "more than a whole radius"},
      {"plate", "speed = 100", "7:9: plate.speed", "sinks about 13.4 of its radius"},
      {"", "threads = 100000", "7:11: threads", "1 <= threads <= 256"},
  };
  for (const Case& c : cases) {
    // The plate's table comes first, the key under test on line 7.
    std::string text = "name = \"h\"\n[plate]\nangle = 60\ndepth = 0.08\nspeed = 0.1\n";
    if (std::string(c.table) == "plate") {
      text = std::string("name = \"h\"\n[plate]\nangle = 60\ndepth = 0.08\nrear_gap = 0.12\n\n") +
             c.line + "\n";
      if (std::string(c.line).rfind("speed", 0) != 0) text += "speed = 0.1\n";
    } else if (std::string(c.table).empty()) {
      text = std::string("name = \"h\"\n\n\n\n\n\n") + c.line +
             "\n[plate]\nangle = 60\ndepth = 0.08\nspeed = 0.1\n";
    } else {
      text += std::string("[") + c.table + "]\n" + c.line + "\n";
    }
    const SceneLoad load = ParseSceneText(text, "h.toml");
    const std::string errors = Joined(load.errors);
    EXPECT_FALSE(load.scene.has_value()) << c.line;
    EXPECT_THAT(errors, HasSubstr(std::string("h.toml:") + c.where + ": ")) << c.line;
    EXPECT_THAT(errors, HasSubstr(c.what)) << c.line;
    // Never a number of 300 digits.
    EXPECT_THAT(errors, Not(::testing::ContainsRegex("[0-9]{25}"))) << c.line;
  }
}

// Issue 10: a frame rate that is not whole is encoded rounded, and said so.
TEST(BadSceneTest, AVideoRateThatIsNotWholeIsWarned) {
  const SceneLoad load = ParseSceneText(
      std::string(kMinimal) + "[render]\nenabled = true\nvideo_fps = 29.97\n", "fps.toml");
  ASSERT_TRUE(load.scene.has_value()) << Joined(load.errors);
  EXPECT_THAT(Joined(load.warnings),
              HasSubstr("fps.toml:8:13: render.video_fps: 29.97 is encoded as 30 frames per "
                        "second"));
}

}  // namespace
}  // namespace furrow
