// The [lesson] table: a title, notes and playback spans over travel, the closing still;
// read into the Scene, compiled into the RenderModel, and bad spans refused with the
// line and column of the value at fault.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "app/frame_builder.h"
#include "app/render_model.h"
#include "app/scene_file.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

const std::string kHead = R"(name = "lesson"
[plate]
angle = 60
depth = 0.08
speed = 0.1
[lesson]
)";

SceneLoad Load(const std::string& lesson, const std::vector<std::string>& overrides = {}) {
  return ParseSceneText(kHead + lesson, "lesson.toml", overrides);
}

std::string Errors(const SceneLoad& load) {
  std::string out;
  for (const SceneIssue& e : load.errors) out += e.Format() + "\n";
  return out;
}

TEST(LessonScene, KeysReachTheRenderModel) {
  const SceneLoad load = Load(R"(title = "Plowing"
notes = [{from = 0.0, to = 0.01, text = "the wedge forms"},
         {from = 0.005, to = 0.02, text = "overlapping notes are shown together"}]
playback = [{from = 0, to = 0.01, frames_per_mm = 8}, {from = 0.05, to = 0.06, frames_per_mm = 1}]
wedge_still = true
still_seconds = 2.5
)");
  ASSERT_TRUE(load.scene) << Errors(load);
  const RenderModel r = CompileRender(*load.scene);
  EXPECT_EQ(r.title, "Plowing");
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_EQ(r.notes[0].text, "the wedge forms");
  EXPECT_DOUBLE_EQ(r.notes[1].from, 0.005);
  ASSERT_EQ(r.playback.size(), 2u);
  EXPECT_DOUBLE_EQ(r.playback[0].frames_per_mm, 8.0);
  EXPECT_DOUBLE_EQ(r.playback[1].to, 0.06);
  EXPECT_TRUE(r.wedge_still);
  EXPECT_DOUBLE_EQ(r.still_seconds, 2.5);
  // Notes by travel, [from, to): the two overlap on [5, 10) mm.
  EXPECT_THAT(NotesAt(r, 0.0), testing::ElementsAre("the wedge forms"));
  EXPECT_EQ(NotesAt(r, 0.007).size(), 2u);
  EXPECT_THAT(NotesAt(r, 0.01), testing::ElementsAre("overlapping notes are shown together"));
  EXPECT_TRUE(NotesAt(r, 0.02).empty());
  EXPECT_EQ(NoteLinesToReserve(r), 2);
}

TEST(LessonScene, SpansCanBeSetFromTheCommandLine) {
  const SceneLoad load = Load("", {"lesson.notes=[{from = 0, to = 0.01, text = \"from --set\"}]",
                                   "lesson.playback=[{from = 0, to = 0.01, frames_per_mm = 4}]"});
  ASSERT_TRUE(load.scene) << Errors(load);
  ASSERT_EQ(load.scene->lesson.notes.size(), 1u);
  EXPECT_EQ(load.scene->lesson.notes[0].text, "from --set");
  EXPECT_DOUBLE_EQ(load.scene->lesson.playback[0].value, 4.0);
}

TEST(LessonScene, TheTitleAndNotesAreDrawn) {
  const SceneLoad load = Load(R"(title = "Plowing"
notes = [{from = 0.0, to = 0.01, text = "the wedge forms"}]
)",
                              {"render.layers=[\"grains\", \"text\"]"});
  ASSERT_TRUE(load.scene) << Errors(load);
  const Model model = CompileModel(*load.scene);
  const RenderModel render = CompileRender(*load.scene);
  Snapshot s;
  s.container_width = 0.6;
  s.container_height = 0.3;
  s.plate_displacement = 0.004;
  const Frame f = BuildFrame(model, render, s, {});
  EXPECT_EQ(f.title, "Plowing");
  ASSERT_FALSE(f.texts.empty());
  EXPECT_EQ(f.texts[0].text, "A = 60°, V = 0.10 m/s, Z = 80 mm");  // the plate, first
  EXPECT_THAT(f.notes, testing::ElementsAre("the wedge forms"));
  EXPECT_EQ(f.note_lines, 1);
  s.plate_displacement = 0.02;
  EXPECT_TRUE(BuildFrame(model, render, s, {}).notes.empty());
  EXPECT_EQ(BuildFrame(model, render, s, {}).note_lines, 1);  // the line stays reserved
}

TEST(LessonScene, BadSpansAreRefusedWhereTheyAre) {
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {"notes = \"text\"\n", "lesson.toml:7:9: lesson.notes: expected an array of tables"},
      {"notes = [1]\n", "lesson.toml:7:10: lesson.notes: element 1 is 1; expected an array"},
      {"notes = [{from = 0, to = 0.01, txt = \"a\"}]\n",
       "lesson.toml:7:32: lesson.notes: element 1: unknown key 'txt'; did you mean 'text'?"},
      {"notes = [{from = 0, to = 0.01}]\n", "lesson.notes: element 1: text is missing"},
      {"notes = [{from = 0, to = 0.01, text = \"\"}]\n",
       "lesson.toml:7:39: lesson.notes: element 1: text must be a non-empty string"},
      {"notes = [{from = 0.02, to = 0.01, text = \"a\"}]\n",
       "element 1: from = 0.02 must be below to = 0.01"},
      {"notes = [{from = -1, to = 0.01, text = \"a\"}]\n",
       "lesson.toml:7:18: lesson.notes: element 1: from must be a number >= 0 (m of travel), got "
       "-1"},
      {"notes = [{to = 0.01, text = \"a\"}]\n", "element 1: from is missing"},
      {"playback = [{from = 0, to = 0.01, frames_per_mm = 0}]\n",
       "element 1: frames_per_mm 0 is not allowed; allowed: frames_per_mm > 0"},
      {"playback = [{from = 0, to = 0.02, frames_per_mm = 4}, {from = 0.01, to = 0.03, "
       "frames_per_mm = 2}]\n",
       "lesson.toml:7:55: lesson.playback: element 2: [0.01, 0.03) overlaps [0, 0.02); give each "
       "travel one frames_per_mm"},
      {"still_seconds = -1\n", "lesson.still_seconds: -1 is out of range"},
      {"stil_seconds = 1\n", "did you mean 'still_seconds'?"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const SceneLoad load = Load(c.text);
    EXPECT_FALSE(load.scene);
    EXPECT_THAT(Errors(load), HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace furrow
