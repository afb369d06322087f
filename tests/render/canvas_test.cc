// Several frames in one picture (render/canvas.h): the panels keep to their cells, a
// colour bar is shared only when every panel shows the same scale, the chart goes under
// the panels; and the parts the canvas needs from single frames: polygons, the notes
// band that holds the layout still, fixed chart axes, bad canvases refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "render/canvas_layout.h"
#include "render/frame_json.h"
#include "render/renderer.h"
#include "tests/render/test_scenes.h"

namespace furrow {
namespace {

using testing::HasSubstr;

std::unique_ptr<Renderer> MakeRenderer(int w = 960, int h = 540) {
  std::string error;
  auto r = Renderer::Create(w, h, DefaultFontPath(), &error);
  EXPECT_TRUE(r) << error;
  return r;
}

bool Inside(const PixelRect& inner, const PixelRect& outer) {
  return inner.x >= outer.x - 1e-9 && inner.y >= outer.y - 1e-9 &&
         inner.Right() <= outer.Right() + 1e-9 && inner.Bottom() <= outer.Bottom() + 1e-9;
}

TEST(Canvas, PanelsStayInTheirCellsAndShareOneColourBar) {
  auto r = MakeRenderer();
  Image img;
  ASSERT_EQ(r->Render(test::GoldenCanvas(), &img), "");
  const CanvasLayout& C = r->last_canvas_layout();
  ASSERT_EQ(C.panels.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_TRUE(Inside(C.panels[i].plot, C.cells[i]));
    // The speed scale is the same everywhere: the panels leave their bar to the canvas.
    EXPECT_TRUE(C.panels[i].bars.empty());
    EXPECT_TRUE(C.panels[i].circle_scale.has_value());
    if (i > 0) {
      EXPECT_GE(C.panels[i].plot.x, C.panels[i - 1].plot.Right());
      EXPECT_DOUBLE_EQ(C.panels[i].plot.y, C.panels[0].plot.y);  // one row, aligned
    }
  }
  ASSERT_TRUE(C.shared_circle_bar);
  ASSERT_EQ(C.bars.size(), 1u);
  EXPECT_EQ(C.bars[0].title, "speed (m/s)");
  EXPECT_GE(C.bars[0].bar.x, C.panels[2].plot.Right());
  EXPECT_LE(C.bars[0].bar.Right(), 960.0);
  ASSERT_TRUE(C.chart);
  EXPECT_GE(C.chart->y, C.panels[0].plot.Bottom());
  EXPECT_LE(C.chart->Bottom(), 540.0);
  ASSERT_TRUE(C.header.notes_band);
  EXPECT_LE(C.header.notes_band->Bottom(), C.panels[0].plot.y);
}

TEST(Canvas, DifferentScalesKeepTheirOwnBars) {
  Canvas c = test::GoldenCanvas();
  c.panels[1].circle_scale.max = 0.2;  // another range: not the same quantity on one scale
  auto r = MakeRenderer();
  Image img;
  ASSERT_EQ(r->Render(c, &img), "");
  const CanvasLayout& C = r->last_canvas_layout();
  EXPECT_FALSE(C.shared_circle_bar);
  EXPECT_TRUE(C.bars.empty());
  for (const Layout& L : C.panels) EXPECT_EQ(L.bars.size(), 1u);

  c = test::GoldenCanvas();
  c.share_color_bars = false;
  ASSERT_EQ(r->Render(c, &img), "");
  EXPECT_FALSE(r->last_canvas_layout().shared_circle_bar);
}

TEST(Canvas, OneColumnStacksThePanels) {
  Canvas c = test::GoldenCanvas();
  c.columns = 1;
  c.rows = 3;
  c.chart.reset();
  auto r = MakeRenderer(960, 1080);
  Image img;
  ASSERT_EQ(r->Render(c, &img), "");
  const CanvasLayout& C = r->last_canvas_layout();
  for (size_t i = 1; i < 3; ++i) EXPECT_GE(C.panels[i].plot.y, C.panels[i - 1].plot.Bottom());
  // The shared bar spans the three plots.
  ASSERT_EQ(C.bars.size(), 1u);
  EXPECT_DOUBLE_EQ(C.bars[0].bar.y, C.panels[0].plot.y);
  EXPECT_DOUBLE_EQ(C.bars[0].bar.Bottom(), C.panels[2].plot.Bottom());
}

TEST(Canvas, TheSameCanvasGivesTheSameBytes) {
  auto r = MakeRenderer();
  Image a, b;
  ASSERT_EQ(r->Render(test::GoldenCanvas(), &a), "");
  ASSERT_EQ(r->Render(test::GoldenScene("chart_16x9"), &b), "");  // something else between
  ASSERT_EQ(r->Render(test::GoldenCanvas(), &b), "");
  EXPECT_TRUE(a.rgba == b.rgba);
}

TEST(Canvas, BadCanvasesAreRefusedWithTheReason) {
  auto r = MakeRenderer();
  Image img;
  Canvas c = test::GoldenCanvas();
  c.columns = 2;
  EXPECT_THAT(r->Render(c, &img), HasSubstr("3 panels do not fit a 2 x 1 grid"));
  c = test::GoldenCanvas();
  c.panels[1].world = {0, 0, 0, 0};
  EXPECT_THAT(r->Render(c, &img), HasSubstr("canvas panel 2: frame.world"));
  c = Canvas();
  EXPECT_THAT(r->Render(c, &img), HasSubstr("no panels"));
  EXPECT_TRUE(img.rgba.empty());  // untouched
}

TEST(Polygon, FillsItsInsideTranslucently) {
  auto r = MakeRenderer(640, 360);
  Frame f;
  f.world = {0.0, 0.0, 0.6, 0.3};
  f.scale_bar = false;
  Polygon p;
  p.points = {{0.1, 0.05}, {0.5, 0.05}, {0.3, 0.25}};
  p.fill = {1.0f, 0.0f, 0.0f, 0.5f};
  f.polygons.push_back(p);
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  const uint8_t* in = img.Pixel(int(L.ToPixelX(0.3)), int(L.ToPixelY(0.1)));
  const uint8_t* out = img.Pixel(int(L.ToPixelX(0.05)), int(L.ToPixelY(0.25)));
  // Half red over the plot's near-white.
  EXPECT_GT(in[0], 240);
  EXPECT_NEAR(in[1], 124, 4);
  EXPECT_GT(out[1], 240);
  // A polygon with too few points is skipped and said so.
  f.polygons[0].points.resize(2);
  ASSERT_EQ(r->Render(f, &img), "");
  EXPECT_EQ(r->last_stats().skipped_items, 1);
}

TEST(Notes, ReservedLinesHoldTheLayoutStill) {
  auto r = MakeRenderer(640, 360);
  Frame f = test::BedFrame();
  f.title = "title";
  f.note_lines = 1;
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const PixelRect without = r->last_layout().plot;
  ASSERT_TRUE(r->last_layout().notes_band);
  f.notes = {"a short note"};
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  EXPECT_DOUBLE_EQ(L.plot.y, without.y);
  EXPECT_DOUBLE_EQ(L.plot.h, without.h);
  ASSERT_EQ(L.note_lines.size(), 1u);
  // A note too long for one line wraps at spaces.
  std::string error;
  std::unique_ptr<Font> font = Font::Open(DefaultFontPath(), &error);
  ASSERT_TRUE(font) << error;
  const std::vector<std::string> lines =
      WrapText(std::string(40, 'x') + " " + std::string(40, 'y'), 300, L.body_px, *font);
  EXPECT_EQ(lines.size(), 2u);
}

TEST(FrameJson, PolygonsNotesAndChartRangesRoundTrip) {
  Frame f = test::BedFrame();
  test::AddWedgePolygon(&f);
  f.notes = {"note"};
  f.note_lines = 2;
  test::AddForceChart(&f, ChartPlacement::kAuto);
  f.chart->x_min = 0.0;
  f.chart->y_max = 200.0;
  f.chart->series[1].dashed = true;
  Frame back;
  ASSERT_EQ(FrameFromJson(FrameToJson(f), &back), "");
  ASSERT_EQ(back.polygons.size(), 1u);
  EXPECT_EQ(back.polygons[0].label, "wedge model");
  EXPECT_EQ(back.polygons[0].points.size(), 3u);
  EXPECT_EQ(back.notes, f.notes);
  EXPECT_EQ(back.note_lines, 2);
  EXPECT_EQ(back.chart->x_min, 0.0);
  EXPECT_TRUE(std::isnan(back.chart->x_max));
  EXPECT_EQ(back.chart->y_max, 200.0);
  EXPECT_TRUE(back.chart->series[1].dashed);
  EXPECT_FALSE(back.chart->series[0].dashed);
}

}  // namespace
}  // namespace furrow
