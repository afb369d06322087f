// Layout at the sizes the figures use: nothing clipped, nothing overlapping, aspect kept.
#include "render/layout.h"

#include <gtest/gtest.h>

#include "render/renderer.h"
#include "tests/render/test_scenes.h"

namespace furrow {
namespace {

struct Size {
  int w, h;
};

class LayoutAtSize : public testing::TestWithParam<Size> {
 protected:
  void SetUp() override {
    std::string error;
    font_ = Font::Open(DefaultFontPath(), &error);
    ASSERT_TRUE(font_) << error;
  }
  std::unique_ptr<Font> font_;
};

bool Inside(const PixelRect& inner, const PixelRect& outer) {
  return inner.x >= outer.x && inner.y >= outer.y && inner.Right() <= outer.Right() &&
         inner.Bottom() <= outer.Bottom();
}
bool Overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.Right() && b.x < a.Right() && a.y < b.Bottom() && b.y < a.Bottom();
}

TEST_P(LayoutAtSize, EverythingFitsAndKeepsTheWorldsAspect) {
  const Size s = GetParam();
  const Frame f = test::GoldenScene("chart_16x9");  // title, header, colour bar, chart, legends
  const Layout L = ComputeLayout(f, s.w, s.h, *font_);
  const PixelRect picture = {0, 0, double(s.w), double(s.h)};
  // The world keeps its aspect to within the one-pixel rounding of the plot's size.
  EXPECT_NEAR(L.plot.w / L.plot.h, f.world.Width() / f.world.Height(), 2.0 / L.plot.h);
  EXPECT_NEAR(L.px_per_m * f.world.Width(), L.plot.w, 1e-9);
  EXPECT_TRUE(Inside(L.plot, picture));
  EXPECT_GE(L.plot.x, L.margin - 1);
  // The plot takes most of the picture: at least 60 % of the width at 16:9, 50 % at 4:3.
  EXPECT_GT(L.plot.w, (s.w * 9 == s.h * 16 ? 0.6 : 0.5) * s.w);
  // Title above the plot, header lines between them.
  EXPECT_GT(L.title_baseline, 0.0);
  ASSERT_FALSE(L.header_baselines.empty());
  EXPECT_GT(L.header_baselines.front(), L.title_baseline);
  EXPECT_LT(L.header_baselines.back() + font_->Descent(L.body_px), L.plot.y);
  // The title fits the width.
  EXPECT_LT(L.plot.x + font_->Measure(f.title, L.title_px), s.w);
  // Colour bar right of the plot, its labels and title inside the picture.
  ASSERT_EQ(L.bars.size(), 1u);
  const ColorBarLayout& b = L.bars[0];
  EXPECT_GE(b.bar.x, L.plot.Right());
  EXPECT_DOUBLE_EQ(b.bar.h, L.plot.h);
  double widest = 0;
  for (const Tick& t : b.ticks) widest = std::max(widest, double(font_->Measure(t.label, L.small_px)));
  EXPECT_LT(b.label_x + widest, b.title_x - font_->Ascent(L.body_px) * 0.5);
  EXPECT_LT(b.title_x + font_->Descent(L.body_px) + 0.5 * font_->Ascent(L.body_px), s.w);
  EXPECT_GE(b.ticks.size(), 3u);
  // The footer line is under the plot and inside the picture.
  EXPECT_GT(L.footer_baseline - font_->Ascent(L.body_px), L.plot.Bottom());
  EXPECT_LT(L.footer_baseline + font_->Descent(L.body_px), s.h);
  // The chart: an inset in the plot's top-right corner at 16:9, under the plot at 4:3.
  ASSERT_TRUE(L.chart);
  EXPECT_TRUE(Inside(*L.chart, picture));
  if (s.w * 3 == s.h * 4) {
    EXPECT_GT(L.chart->y, L.footer_baseline);
    EXPECT_FALSE(Overlap(*L.chart, L.plot));
  } else {
    EXPECT_TRUE(Inside(*L.chart, L.plot));
    EXPECT_GT(L.chart->x, L.plot.x + 0.5 * L.plot.w);
    // Above the bed: the chart's bottom is higher than the 0.2 m free surface + a pile.
    EXPECT_LT(L.chart->Bottom(), L.ToPixelY(0.2));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, LayoutAtSize,
                         testing::Values(Size{640, 360}, Size{1280, 720}, Size{1920, 1080},
                                         Size{3840, 2160}, Size{1024, 768}, Size{640, 480}),
                         [](const testing::TestParamInfo<Size>& info) {
                           return std::to_string(info.param.w) + "x" + std::to_string(info.param.h);
                         });

TEST(ResolveScale, FromTheDataWhenNotGiven) {
  ColorScale s;
  ColorScale r = ResolveScale(s, {3.0, NAN, -1.0, 8.0});
  EXPECT_DOUBLE_EQ(r.min, -1.0);
  EXPECT_DOUBLE_EQ(r.max, 8.0);
  s.log = true;
  r = ResolveScale(s, {0.0, 1e-4, -1.0, 1e-1});  // log: only positive values count
  EXPECT_DOUBLE_EQ(r.min, 1e-4);
  EXPECT_DOUBLE_EQ(r.max, 1e-1);
  r = ResolveScale(ColorScale(), {2.0, 2.0});  // flat: widened
  EXPECT_LT(r.min, 2.0);
  EXPECT_GT(r.max, 2.0);
  r = ResolveScale(ColorScale(), {});
  EXPECT_LT(r.min, r.max);
  ColorScale given{Colormap::kMagma, 1.0, 5.0, false, "", ""};
  r = ResolveScale(given, {100.0});
  EXPECT_DOUBLE_EQ(r.max, 5.0);
}

TEST(AxisTitle, LabelAndUnit) {
  EXPECT_EQ(AxisTitle("speed", "m/s"), "speed (m/s)");
  EXPECT_EQ(AxisTitle("I", ""), "I");
  EXPECT_EQ(AxisTitle("", "N/m"), "N/m");
}

}  // namespace
}  // namespace furrow
