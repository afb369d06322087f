// furrow render through the binary on tiny runs: several runs side by side (aligned on
// travel, a panel each), the lesson's playback and closing still, and --golden.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "render/frame_json.h"
#include "render/image.h"
#include "render/png_io.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing_support::kTiny;

using testing_support::Furrow;
using Result = testing_support::ShellResult;

int CountPngs(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

class RenderCommandTest : public testing_support::TestFolder {
 protected:
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  // The tiny scene (3 snapshots over 10 mm) with its bed cached in the test's folder.
  void Run(const std::string& name, const std::string& extra = "") const {
    const Result r = Furrow("run " + kTiny + " -q -o " + Out(name) + " --set 'bed.cache_dir=\"" +
                            Out("cache") + "\"' " + extra);
    ASSERT_EQ(r.code, 0) << r.output;
  }
};

TEST_F(RenderCommandTest, SeveralRunsSideBySideAlignedOnTravel) {
  Run("A30", "--set plate.angle=30");
  Run("A60");
  const Result r = Furrow("render " + Out("A30") + " " + Out("A60") + " -o " + Out("both") +
                          " --size 960x540 --no-video --frame-json " + Out("last.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 frames"));  // one per snapshot of the first run
  Image frame;
  ASSERT_EQ(ReadPng(Out("both") + "/frames/00003.png", &frame), "");
  EXPECT_EQ(frame.width, 960);
  // The first panel of the last frame: the run made with --set plate.angle=30 is drawn
  // with its own angle (the overrides saved with the run are applied again).
  Frame panel;
  ASSERT_EQ(ReadFrameJson(Out("last.json"), &panel), "");
  EXPECT_THAT(panel.title, HasSubstr("A = 30°"));
  // One column, two rows.
  const Result stacked = Furrow("render " + Out("A30") + " " + Out("A60") + " --grid 1x2 -o " +
                                Out("stacked") + " --size 640x720 --no-video");
  ASSERT_EQ(stacked.code, 0) << stacked.output;
  ASSERT_EQ(ReadPng(Out("stacked") + "/frames/00001.png", &frame), "");
  EXPECT_EQ(frame.height, 720);
}

TEST_F(RenderCommandTest, AGridTooSmallOrMisspeltIsBadInput) {
  Run("a");
  for (const char* grid : {"1x1", "3", "0x2", "2x20"}) {
    SCOPED_TRACE(grid);
    const Result r = Furrow("render " + Out("a") + " " + Out("a") + " --grid " + grid);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("--grid"));
  }
  EXPECT_EQ(Furrow("render " + Out("a") + " " + Out("missing")).code, 2);
}

TEST_F(RenderCommandTest, TheLessonsPlaybackAndClosingStill) {
  // 2 frames per mm over the first 5 mm, 1 per mm after: 1 + 10 + 5 frames, then the still.
  const std::string lesson =
      "--set render.frames_per_mm=1 --set analysis.pile=true --set lesson.wedge_still=true "
      "--set 'lesson.playback=[{from = 0, to = 0.005, frames_per_mm = 2}]' "
      "--set 'lesson.notes=[{from = 0, to = 0.005, text = \"the wedge forms\"}]' "
      "--set 'lesson.title=\"A lesson\"'";
  Run("run", lesson);
  const Result r = Furrow("render " + Out("run") + " -o " + Out("replay") +
                          " --size 640x360 --no-video --frame-json " + Out("last.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("17 frames"));
  EXPECT_TRUE(fs::exists(Out("replay") + "/wedge_still.png"));
  EXPECT_EQ(CountPngs(Out("replay") + "/frames"), 17);
  Frame last;
  ASSERT_EQ(ReadFrameJson(Out("last.json"), &last), "");
  EXPECT_EQ(last.title, "A lesson");
  EXPECT_EQ(last.note_lines, 1);
  EXPECT_TRUE(last.notes.empty());  // the note's interval is over at 10 mm
  // Rendered during the run as well, the same number of frames and the still.
  Run("live", lesson + " --set render.enabled=true --set render.video=false");
  EXPECT_EQ(CountPngs(Out("live") + "/frames"), 17);
  EXPECT_TRUE(fs::exists(Out("live") + "/wedge_still.png"));
}

// The same pictures, byte for byte, whatever llvmpipe's thread count (and from one process
// to the next): rendered once, then again with 1, 2 and 4 rasteriser threads against the
// first as goldens, with --tolerance exact.
TEST_F(RenderCommandTest, PicturesDoNotDependOnTheRasterizerThreads) {
  Run("a", "--set plate.angle=40");
  Run("b");
  const std::string render = "render " + Out("a") + " " + Out("b") + " --size 960x540 --no-video";
  const Result first = Furrow(render + " -o " + Out("first"), "LP_NUM_THREADS=0");
  ASSERT_EQ(first.code, 0) << first.output;
  for (const char* threads : {"1", "2", "4"}) {
    SCOPED_TRACE(threads);
    const Result r = Furrow(
        render + " -o " + Out("again") + " --golden " + Out("first") + "/frames --tolerance exact",
        std::string("LP_NUM_THREADS=") + threads);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("3 images: 3 identical"));
  }
}

TEST_F(RenderCommandTest, GoldenFramesOfOnesOwnScene) {
  Run("run");
  const std::string render = "render " + Out("run") + " --size 640x360 --no-video -o ";
  ASSERT_EQ(Furrow(render + Out("first")).code, 0);
  // The project keeps two of the frames as its goldens.
  fs::create_directories(Out("golden"));
  for (const char* name : {"00001.png", "00003.png"}) {
    fs::copy_file(Out("first") + "/frames/" + name, Out("golden") + "/" + name);
  }
  Result r = Furrow(render + Out("again") + " --golden " + Out("golden"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("identical  00001.png\nidentical  00003.png"));
  // A golden that no longer matches.
  Image changed;
  ASSERT_EQ(ReadPng(Out("golden") + "/00003.png", &changed), "");
  for (int y = 100; y < 140; ++y) {
    for (int x = 300; x < 340; ++x) changed.Pixel(x, y)[0] = 255 - changed.Pixel(x, y)[0];
  }
  ASSERT_EQ(WritePng(changed, Out("golden") + "/00003.png"), "");
  r = Furrow(render + Out("again") + " --golden " + Out("golden") + " --diff-dir " + Out("diffs"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("DIFFERS    00003.png"));
  EXPECT_TRUE(fs::exists(Out("diffs") + "/00003.diff.png"));
  // A golden of a frame the render does not make, and no golden folder: bad input.
  fs::copy_file(Out("first") + "/frames/00001.png", Out("golden") + "/00009.png");
  r = Furrow(render + Out("again") + " --golden " + Out("golden"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("BAD INPUT  00009.png"));
  r = Furrow(render + Out("again") + " --golden " + Out("nowhere"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--golden " + Out("nowhere") + ": no such folder"));
}

}  // namespace
}  // namespace furrow
