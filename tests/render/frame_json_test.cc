#include "render/frame_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/render/test_scenes.h"

namespace furrow {
namespace {

using testing::HasSubstr;

TEST(FrameJson, RoundTripKeepsEveryLayer) {
  Frame f = test::GoldenScene("grid_log_magma");
  test::AddHeader(&f);
  test::AddDisplacementArrows(&f);
  test::AddForceChart(&f, ChartPlacement::kInsetTopLeft);
  f.texts.push_back({"label", TextPlacement::kWorld, 0.1, 0.25});
  Frame g;
  ASSERT_EQ(FrameFromJson(FrameToJson(f), &g), "");
  EXPECT_DOUBLE_EQ(g.world.x1, f.world.x1);
  EXPECT_EQ(g.title, f.title);
  ASSERT_EQ(g.circles.size(), f.circles.size());
  EXPECT_NEAR(g.circles[10].x, f.circles[10].x, 1e-9);
  EXPECT_NEAR(g.circles[10].r, f.circles[10].r, 1e-9);
  EXPECT_EQ(g.circle_alpha, f.circle_alpha);
  ASSERT_EQ(g.arrows.items.size(), f.arrows.items.size());
  EXPECT_EQ(g.arrows.scale, 2.0);
  ASSERT_TRUE(g.grid);
  EXPECT_EQ(g.grid->nx, 120);
  EXPECT_EQ(g.grid->scale.map, Colormap::kMagma);
  EXPECT_TRUE(g.grid->scale.log);
  ASSERT_TRUE(g.grid->contour_level);
  EXPECT_DOUBLE_EQ(*g.grid->contour_level, 1e-3);
  // NaN cells survive as null.
  int nan_f = 0, nan_g = 0;
  for (double v : f.grid->values) nan_f += std::isnan(v);
  for (double v : g.grid->values) nan_g += std::isnan(v);
  EXPECT_GT(nan_f, 0);
  EXPECT_EQ(nan_g, nan_f);
  ASSERT_EQ(g.polylines.size(), 2u);
  EXPECT_TRUE(g.polylines[0].dashed);
  EXPECT_EQ(g.polylines[0].label, f.polylines[0].label);
  ASSERT_TRUE(g.chart);
  EXPECT_EQ(g.chart->placement, ChartPlacement::kInsetTopLeft);
  ASSERT_EQ(g.chart->series.size(), 2u);
  EXPECT_EQ(g.chart->series[1].y.size(), f.chart->series[1].y.size());
  ASSERT_EQ(g.texts.size(), f.texts.size());
  EXPECT_EQ(g.texts.back().placement, TextPlacement::kWorld);
  // And once more: the text is a fixed point.
  EXPECT_EQ(FrameToJson(g), FrameToJson(f));
}

TEST(FrameJson, ErrorsNameTheKey) {
  Frame f;
  EXPECT_THAT(FrameFromJson("{", &f), HasSubstr("not valid JSON"));
  EXPECT_THAT(FrameFromJson("[]", &f), HasSubstr("expected a JSON object"));
  EXPECT_THAT(FrameFromJson(R"({"world": [0, 0, 1]})", &f), HasSubstr("frame.world"));
  EXPECT_THAT(FrameFromJson(R"({"circles": [[0, 0]]})", &f), HasSubstr("frame.circles[]"));
  EXPECT_THAT(FrameFromJson(R"({"circles": [[0, "a", 1]]})", &f), HasSubstr("expected a number"));
  EXPECT_THAT(FrameFromJson(R"({"grid": {"scale": {"colormap": "jet"}}})", &f),
              HasSubstr("frame.grid.scale.colormap: 'jet' is not one of"));
  EXPECT_THAT(FrameFromJson(R"({"title": 3})", &f), HasSubstr("frame.title: wrong type"));
  EXPECT_THAT(FrameFromJson(R"({"chart": {"placement": "middle"}})", &f),
              HasSubstr("frame.chart.placement"));
  EXPECT_THAT(ReadFrameJson("/nonexistent.json", &f), HasSubstr("cannot read /nonexistent.json"));
}

TEST(FrameJson, TheStoredSimulationFrameReads) {
  Frame f;
  ASSERT_EQ(ReadFrameJson(std::string(FURROW_TEST_DATA) + "/sim_frame.json", &f), "");
  EXPECT_GT(f.circles.size(), 1000u);
  EXPECT_GT(f.world.Width(), 0.0);
}

}  // namespace
}  // namespace furrow
