// Golden-image regression: each scene rendered headless and compared with media/golden/.
// Exact match first; else it fails when more than 0.1 % of pixels differ by more than 2/255,
// any by more than 32/255, or the RMS is above 1.0 (ImageTolerance). On failure the actual
// picture and a difference image go to <cwd>/golden_out/. A missing golden image fails.
// FURROW_UPDATE_GOLDEN=1 (make update-golden) writes the goldens instead of comparing.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/frame_json.h"
#include "render/image_compare.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "tests/render/golden_check.h"
#include "tests/render/test_scenes.h"

namespace furrow {
namespace {

Image RenderScene(const Frame& frame, int width, int height) {
  std::string error;
  auto renderer = Renderer::Create(width, height, DefaultFontPath(), &error);
  EXPECT_TRUE(renderer) << error;
  Image image;
  if (renderer) {
    EXPECT_EQ(renderer->Render(frame, &image), "");
  }
  return image;
}

class GoldenScene : public testing::TestWithParam<const char*> {};

TEST_P(GoldenScene, MatchesGolden) {
  const std::string name = GetParam();
  int w = 640, h = 360;
  if (name == "chart_16x9") {
    w = 800;
    h = 450;
  } else if (name == "layout_4x3") {
    w = 640;
    h = 480;
  }
  const Image image = RenderScene(test::GoldenScene(name), w, h);
  ASSERT_EQ(image.width, w);
  CheckGolden(name, image);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenScene,
                         testing::Values("flat_grains", "viridis_speed", "arrows_magma",
                                         "grid_log_magma", "diverging_grid", "chart_16x9",
                                         "layout_4x3"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

// One frame of a short fixed simulation, stored as JSON (tests/data/sim_frame.json): the
// demo scene over 2 cm of travel, made by
//   furrow run scenes/demo.toml -o RUN --set plate.travel=0.02 --set render.enabled=false
//     --set output.snapshot_interval=0.02 --set 'analysis.fields=[]' --set analysis.fit=false
//     --set analysis.shear_band=false --set analysis.pile=false --set analysis.wedge_model=false
//   furrow render RUN --size 800x450 --no-video --frame-json tests/data/sim_frame.json
// then `make update-golden` (look at media/golden/sim_frame.png before committing).
TEST(GoldenSimFrame, MatchesGolden) {
  Frame frame;
  ASSERT_EQ(ReadFrameJson(std::string(FURROW_TEST_DATA) + "/sim_frame.json", &frame), "");
  ASSERT_GT(frame.circles.size(), 100u);
  CheckGolden("sim_frame", RenderScene(frame, 800, 450));
}

// Three panels in one picture (render/canvas.h): shared colour bar, shared chart with
// dashed series on fixed axes, a note band, the wedge polygon.
TEST(GoldenCanvas, MatchesGolden) {
  std::string error;
  auto renderer = Renderer::Create(960, 540, DefaultFontPath(), &error);
  ASSERT_TRUE(renderer) << error;
  Image image;
  ASSERT_EQ(renderer->Render(test::GoldenCanvas(), &image), "");
  CheckGolden("canvas_3x1", image);
}

// The comparison itself: a missing golden and a changed picture fail, with the files written.
Image g_probe;  // EXPECT_FATAL_FAILURE's statement may not use locals

TEST(GoldenCheck, MissingGoldenFails) {
  if (std::getenv("FURROW_UPDATE_GOLDEN")) GTEST_SKIP() << "would write the golden";
  g_probe = RenderScene(test::GoldenScene("flat_grains"), 640, 360);
  EXPECT_FATAL_FAILURE(CheckGolden("no_such_scene", g_probe), "golden image missing");
  EXPECT_TRUE(std::filesystem::exists("golden_out/no_such_scene.actual.png"));
}

TEST(GoldenCheck, ChangedPictureFailsWithADifferenceImage) {
  if (std::getenv("FURROW_UPDATE_GOLDEN")) GTEST_SKIP() << "would write the golden";
  g_probe = RenderScene(test::GoldenScene("flat_grains"), 640, 360);
  // A 20 x 20 px black square: 0.17 % of the pixels, far beyond 32/255.
  for (int y = 200; y < 220; ++y) {
    for (int x = 300; x < 320; ++x)
      g_probe.Pixel(x, y)[0] = g_probe.Pixel(x, y)[1] = g_probe.Pixel(x, y)[2] = 0;
  }
  std::filesystem::remove("golden_out/changed_probe.diff.png");
  EXPECT_FATAL_FAILURE(CheckGolden("flat_grains", g_probe, "changed_probe"), "differs from");
  EXPECT_TRUE(std::filesystem::exists("golden_out/changed_probe.diff.png"));
}

}  // namespace
}  // namespace furrow
