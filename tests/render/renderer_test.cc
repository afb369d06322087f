// The picture means what it says: geometry lands on the pixels the layout promises, colour
// bars and grids agree with the colour map, text leaves ink. Plus bad input.
#include "render/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "render/canvas.h"
#include "render/colormap.h"
#include "tests/render/test_scenes.h"

namespace furrow {
namespace {

using testing::HasSubstr;

constexpr Rgba kRed = {1.0f, 0.0f, 0.0f, 1.0f};

std::unique_ptr<Renderer> MakeRenderer(int w = 640, int h = 360) {
  std::string error;
  auto r = Renderer::Create(w, h, DefaultFontPath(), &error);
  EXPECT_TRUE(r) << error;
  return r;
}

// A frame with nothing around the plot: the world is 0.6 m x 0.3 m.
Frame BareFrame() {
  Frame f;
  f.world = {0.0, 0.0, 0.6, 0.3};
  f.scale_bar = false;
  return f;
}

int Channel(float c) { return static_cast<int>(std::lround(c * 255.0f)); }

// Largest channel difference between a pixel and a colour.
int Delta(const Image& img, int x, int y, const Rgba& c) {
  const uint8_t* p = img.Pixel(x, y);
  return std::max({std::abs(p[0] - Channel(c.r)), std::abs(p[1] - Channel(c.g)),
                   std::abs(p[2] - Channel(c.b))});
}

TEST(Renderer, DiskCoversTheExpectedPixels) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  Circle c;
  c.x = 0.31;
  c.y = 0.14;
  c.r = 0.025;
  c.color = kRed;
  f.circles.push_back(c);
  f.circle_outline = false;
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  const double cx = L.ToPixelX(c.x), cy = L.ToPixelY(c.y), rp = c.r * L.px_per_m;
  ASSERT_GT(rp, 10.0);
  double covered = 0.0;  // sum of per-pixel coverage read back from the red channel's blend
  const Rgba bg = f.plot_background;
  for (int y = static_cast<int>(cy - rp - 3); y <= static_cast<int>(cy + rp + 3); ++y) {
    for (int x = static_cast<int>(cx - rp - 3); x <= static_cast<int>(cx + rp + 3); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d < rp - 1.0) {
        EXPECT_LE(Delta(img, x, y, kRed), 1) << x << "," << y;
      }
      if (d > rp + 1.0) {
        EXPECT_LE(Delta(img, x, y, bg), 1) << x << "," << y;
      }
      // Green goes from the background's to 0 as coverage goes from 0 to 1.
      covered += 1.0 - img.Pixel(x, y)[1] / (255.0 * bg.g);
    }
  }
  // Analytic AA conserves area to well under a pixel ring: within 1 % of pi r^2.
  EXPECT_NEAR(covered, M_PI * rp * rp, 0.01 * M_PI * rp * rp);
}

// Index of the last dark pixel along a row, scanning from x0 to x1.
int LastDarkX(const Image& img, int y, int x0, int x1) {
  int last = -1;
  for (int x = x0; x <= x1; ++x) {
    if (img.Pixel(x, y)[0] < 128) last = x;
  }
  return last;
}

TEST(Renderer, ArrowEndsWhereItsLengthSays) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  f.arrows.color = {0.0f, 0.0f, 0.0f, 1.0f};
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  // Put the arrow's axis through the centres of one pixel row (column), so that the tip is
  // covered more than half exactly up to the pixel whose centre is inside the head.
  const int row = static_cast<int>(L.ToPixelY(0.15));
  const double y = L.world.y0 + (L.plot.Bottom() - (row + 0.5)) / L.px_per_m;
  // 50 mm drawn x2 = 100 mm long from x = 0.1 m: the tip is at x = 0.2 m.
  f.arrows.items = {{0.1, y, 0.05, 0.0}};
  f.arrows.scale = 2.0;
  ASSERT_EQ(r->Render(f, &img), "");
  const double tip = L.ToPixelX(0.2);
  const int last =
      LastDarkX(img, row, static_cast<int>(L.plot.x), static_cast<int>(L.plot.Right()) - 2);
  EXPECT_GT(last + 0.5, tip - 1.0);
  EXPECT_LE(last + 0.5, tip);
  // Nothing drawn beyond the tip but its anti-aliased fringe (< 1.2 px for a 2:1 head).
  for (int x = static_cast<int>(tip + 1.2); x < static_cast<int>(tip) + 10; ++x) {
    EXPECT_GT(img.Pixel(x, row)[0], 240) << x;
  }
  // The shaft starts at the origin.
  EXPECT_LT(img.Pixel(static_cast<int>(L.ToPixelX(0.1)) + 1, row)[0], 128);

  // A vertical arrow of 30 mm (scale 1) upwards from y = 0.1 m ends at y = 0.13 m.
  const int col = static_cast<int>(L.ToPixelX(0.4));
  const double x = L.world.x0 + (col + 0.5 - L.plot.x) / L.px_per_m;
  f.arrows.items = {{x, 0.1, 0.0, 0.03}};
  f.arrows.scale = 1.0;
  ASSERT_EQ(r->Render(f, &img), "");
  int top = -1;
  for (int yy = static_cast<int>(L.plot.y) + 2; yy < static_cast<int>(L.plot.Bottom()); ++yy) {
    if (img.Pixel(col, yy)[0] < 128) {
      top = yy;
      break;
    }
  }
  const double tip_y = L.ToPixelY(0.13);
  EXPECT_GE(top + 0.5, tip_y);
  EXPECT_LT(top + 0.5, tip_y + 1.0);
}

TEST(Renderer, ArrowHeadGrowsWithTheVector) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  f.arrows.color = {0.0f, 0.0f, 0.0f, 1.0f};
  Image img;
  // Count dark pixels of a short and a longer (still below the head cap) arrow's head region:
  // the head's area grows with its length squared.
  auto head_pixels = [&](double len) {
    f.arrows.items = {{0.1, 0.15, len, 0.0}};
    EXPECT_EQ(r->Render(f, &img), "");
    const Layout& L = r->last_layout();
    int n = 0;
    for (int y = static_cast<int>(L.ToPixelY(0.15)) - 12;
         y <= static_cast<int>(L.ToPixelY(0.15)) + 12; ++y) {
      for (int x = static_cast<int>(L.ToPixelX(0.1));
           x < static_cast<int>(L.ToPixelX(0.1 + len)) + 2; ++x) {
        if (img.Pixel(x, y)[0] < 128) ++n;
      }
    }
    return n;
  };
  const int short_n = head_pixels(0.01), long_n = head_pixels(0.02);
  EXPECT_GT(long_n, short_n * 1.6);
}

TEST(Renderer, ColorBarMapsTheGridRangeToTheMapEnds) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  ScalarGrid g;
  g.nx = 10;
  g.ny = 5;
  g.cell_w = 0.06;
  g.cell_h = 0.06;
  for (int k = 0; k < g.nx * g.ny; ++k) g.values.push_back(2.0 + 5.0 * k / (g.nx * g.ny - 1));
  g.scale.map = Colormap::kViridis;  // range from the data: [2, 7]
  f.grid = g;
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  ASSERT_EQ(L.grid_bar, 0);
  const ColorBarLayout& bar = L.bars[0];
  EXPECT_DOUBLE_EQ(bar.scale.min, 2.0);
  EXPECT_DOUBLE_EQ(bar.scale.max, 7.0);
  const int bx = static_cast<int>(bar.bar.x + bar.bar.w / 2);
  // The bar's bottom row is the map's low end, its top row the high end (half a row in).
  EXPECT_LE(
      Delta(img, bx, static_cast<int>(bar.bar.Bottom()) - 1, MapColor(Colormap::kViridis, 0.0)), 2);
  EXPECT_LE(Delta(img, bx, static_cast<int>(bar.bar.y), MapColor(Colormap::kViridis, 1.0)), 2);
  // The cells holding the minimum (first) and maximum (last) value have those colours.
  const int x_min = static_cast<int>(L.ToPixelX(0.03)), y_min = static_cast<int>(L.ToPixelY(0.03));
  const int x_max = static_cast<int>(L.ToPixelX(0.57)), y_max = static_cast<int>(L.ToPixelY(0.27));
  EXPECT_LE(Delta(img, x_min, y_min, MapColor(Colormap::kViridis, 0.0)), 1);
  EXPECT_LE(Delta(img, x_max, y_max, MapColor(Colormap::kViridis, 1.0)), 1);
}

TEST(Renderer, SmoothGridInterpolatesBetweenCellCentres) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  ScalarGrid g;
  g.nx = 2;
  g.ny = 1;
  g.cell_w = 0.3;
  g.cell_h = 0.3;
  g.values = {0.0, 1.0};
  g.scale = {Colormap::kViridis, 0.0, 1.0, false, "", ""};
  g.smooth = true;
  f.grid = g;
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const Layout& L = r->last_layout();
  const int y = static_cast<int>(L.ToPixelY(0.15));
  const Rgba lo = MapColor(Colormap::kViridis, 0.0), hi = MapColor(Colormap::kViridis, 1.0);
  // At the cell centres the map's ends; half-way between them the mean of the two colours
  // (colours are interpolated, in 8 bits: within 2/255).
  EXPECT_LE(Delta(img, static_cast<int>(L.ToPixelX(0.15)), y, lo), 2);
  EXPECT_LE(Delta(img, static_cast<int>(L.ToPixelX(0.45)), y, hi), 2);
  const Rgba mid = {(lo.r + hi.r) / 2, (lo.g + hi.g) / 2, (lo.b + hi.b) / 2, 1.0f};
  EXPECT_LE(Delta(img, static_cast<int>(L.ToPixelX(0.3)), y, mid), 2);
}

TEST(Renderer, LogScalePutsOneThousandthWhereItsTickSays) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  ScalarGrid g;
  g.nx = 3;
  g.ny = 1;
  g.cell_w = 0.2;
  g.cell_h = 0.3;
  g.values = {1e-5, 1e-3, 1e-1};
  g.scale = {Colormap::kMagma, 1e-5, 1e-1, true, "I", ""};
  f.grid = g;
  Image img;
  ASSERT_EQ(r->Render(f, &img), "");
  const ColorBarLayout& bar = r->last_layout().bars.at(0);
  const Tick* tick = nullptr;
  for (const Tick& t : bar.ticks) {
    if (t.label == "10\u207b\u00b3") tick = &t;
  }
  ASSERT_NE(tick, nullptr) << "no 10^-3 tick";
  EXPECT_NEAR(tick->position, 0.5, 1e-12);
  const int y = static_cast<int>(std::round(bar.bar.Bottom() - tick->position * bar.bar.h));
  const int bx = static_cast<int>(bar.bar.x + bar.bar.w / 2);
  // The bar at the tick has the map's middle colour ...
  const Rgba mid = MapColor(Colormap::kMagma, 0.5);
  EXPECT_LE(Delta(img, bx, y, mid), 3);
  // ... the tick mark is drawn there, right of the bar ...
  EXPECT_LT(img.Pixel(static_cast<int>(bar.bar.Right() + bar.tick_length / 2), y)[0], 100);
  // ... and the grid cell holding 1e-3 has the same colour.
  const Layout& L = r->last_layout();
  EXPECT_LE(Delta(img, static_cast<int>(L.ToPixelX(0.3)), static_cast<int>(L.ToPixelY(0.15)), mid),
            1);
}

TEST(Renderer, ALogAxisSpacesDecadesEvenly) {
  // Dots at x = 1, 10 and 100 on a log axis: the middle one halfway between the others.
  auto r = MakeRenderer(800, 500);
  Chart c;
  c.x_log = true;
  ChartSeries dots{"", {1.0, 10.0, 100.0}, {1.0, 1.0, 1.0}};
  dots.markers = true;
  dots.color = kRed;
  c.series = {dots};
  Canvas canvas;
  canvas.charts = {c};
  Image img;
  ASSERT_EQ(r->Render(canvas, &img), "");
  // The red columns, grouped into dots.
  std::vector<std::vector<int>> groups;
  for (int x = 0; x < img.width; ++x) {
    bool red = false;
    for (int y = 0; y < img.height && !red; ++y) red = Delta(img, x, y, kRed) < 40;
    if (!red) continue;
    if (groups.empty() || x > groups.back().back() + 1) groups.emplace_back();
    groups.back().push_back(x);
  }
  ASSERT_EQ(groups.size(), 3u);
  std::vector<double> centre;
  for (const auto& g : groups) centre.push_back(0.5 * (g.front() + g.back()));
  EXPECT_GT(centre[1] - centre[0], 100.0);
  EXPECT_NEAR(centre[1] - centre[0], centre[2] - centre[1], 1.5);
}

TEST(Renderer, TextIsDrawn) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  Image blank, titled;
  ASSERT_EQ(r->Render(f, &blank), "");
  f.title = "Drag and lift, \u03bc = 0.46";
  f.texts.push_back({"t = 0.512 s"});
  ASSERT_EQ(r->Render(f, &titled), "");
  const Layout& L = r->last_layout();
  // Dark pixels in the title's line, where the blank picture has none.
  int inked = 0, blank_inked = 0;
  for (int y = static_cast<int>(L.title_baseline) - L.title_px; y <= L.title_baseline; ++y) {
    for (int x = 0; x < 300; ++x) {
      if (titled.Pixel(x, y)[0] < 100) ++inked;
      if (blank.Pixel(x, y)[0] < 100) ++blank_inked;
    }
  }
  EXPECT_EQ(blank_inked, 0);
  EXPECT_GT(inked, 100);
  ASSERT_EQ(L.header_baselines.size(), 1u);
}

TEST(Renderer, SameFrameGivesSameBytes) {
  auto r = MakeRenderer();
  const Frame f = test::GoldenScene("chart_16x9");
  Image a, b;
  ASSERT_EQ(r->Render(f, &a), "");
  ASSERT_EQ(r->Render(test::GoldenScene("grid_log_magma"), &b), "");
  ASSERT_EQ(r->Render(f, &b), "");
  EXPECT_TRUE(a.rgba == b.rgba);
}

TEST(Renderer, PictureIsOpaque) {
  auto r = MakeRenderer();
  Image img;
  ASSERT_EQ(r->Render(test::GoldenScene("arrows_magma"), &img), "");
  for (size_t i = 3; i < img.rgba.size(); i += 4) ASSERT_EQ(img.rgba[i], 255) << i / 4;
}

// --- bad input ---------------------------------------------------------------------------

TEST(RendererBadInput, EmptyFrameIsAClearError) {
  auto r = MakeRenderer();
  Image img;
  EXPECT_THAT(r->Render(Frame(), &img), HasSubstr("frame.world"));
  EXPECT_EQ(img.width, 0);  // untouched
}

TEST(RendererBadInput, FrameWithNothingInItRendersBlank) {
  auto r = MakeRenderer();
  Image img;
  EXPECT_EQ(r->Render(BareFrame(), &img), "");
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(r->last_stats().skipped_items, 0);
}

TEST(RendererBadInput, NanCoordinatesAreSkippedAndCounted) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  Circle ok;
  ok.x = 0.3;
  ok.y = 0.15;
  ok.r = 0.01;
  Circle bad = ok;
  bad.x = NAN;
  Circle negative = ok;
  negative.r = -0.01;
  f.circles = {ok, bad, negative};
  f.arrows.items = {{NAN, 0.1, 0.01, 0.0}, {0.1, 0.1, INFINITY, 0.0}};
  Polyline line;
  line.points = {{0.0, 0.0}, {NAN, 0.1}, {0.2, 0.2}};
  f.polylines.push_back(line);
  Image img;
  EXPECT_EQ(r->Render(f, &img), "");
  EXPECT_EQ(r->last_stats().skipped_items, 5);
  ASSERT_EQ(r->last_stats().warnings.size(), 3u);
  EXPECT_THAT(r->last_stats().warnings[0], HasSubstr("2 circle(s)"));
}

TEST(RendererBadInput, NanWorldRectIsAnError) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  f.world.x1 = NAN;
  Image img;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("non-finite"));
  f = BareFrame();
  f.world.y1 = -1.0;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("must be > 0"));
}

TEST(RendererBadInput, MisshapenGridIsAnError) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  ScalarGrid g;
  g.nx = 4;
  g.ny = 3;
  g.cell_w = g.cell_h = 0.01;
  g.values.assign(11, 1.0);
  f.grid = g;
  Image img;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("values has 11 entries, nx * ny = 12"));
  f.grid->values.assign(12, 1.0);
  f.grid->cell_w = 0.0;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("cell_w"));
}

TEST(RendererBadInput, ChartSeriesOfUnequalLengthIsAnError) {
  auto r = MakeRenderer();
  Frame f = BareFrame();
  f.chart = Chart();
  f.chart->series.push_back({"drag", {0, 1, 2}, {0, 1}});
  Image img;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("'drag' has 3 x values and 2 y values"));
}

TEST(RendererBadInput, NonFiniteSettingsAreErrors) {
  auto r = MakeRenderer();
  Image img;
  Frame f = BareFrame();
  f.circle_alpha = NAN;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("circle_alpha"));
  f = BareFrame();
  f.texts.push_back({"t = 1 s"});
  f.texts.back().size = 0.0;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("size must be finite and > 0 (text 't = 1 s')"));
  f = BareFrame();
  f.chart = Chart();
  f.chart->inset_width = INFINITY;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("inset_width"));
  f = BareFrame();
  f.arrows.scale = -1.0;
  EXPECT_THAT(r->Render(f, &img), HasSubstr("frame.arrows.scale"));
  EXPECT_EQ(img.width, 0);
}

TEST(RendererBadInput, DegenerateDataStillRenders) {
  auto r = MakeRenderer();
  Image img;
  // A chart at the start of a run: an empty series, one point, a NaN gap, a flat line.
  Frame f = BareFrame();
  f.chart = Chart();
  f.chart->series = {{"empty", {}, {}},
                     {"one", {0.0}, {5.0}},
                     {"gap", {0.0, 1.0, 2.0}, {1.0, NAN, 3.0}},
                     {"flat", {0.0, 0.0}, {2.0, 2.0}}};
  EXPECT_EQ(r->Render(f, &img), "");
  // A grid with nothing finite in it (log scale too), and one whose values are all equal.
  f = BareFrame();
  ScalarGrid g;
  g.nx = 4;
  g.ny = 2;
  g.cell_w = g.cell_h = 0.05;
  g.values.assign(8, NAN);
  g.scale.log = true;
  g.contour_level = 1e-3;
  f.grid = g;
  EXPECT_EQ(r->Render(f, &img), "");
  f.grid->values.assign(8, 0.5);
  f.grid->scale.log = false;
  EXPECT_EQ(r->Render(f, &img), "");
  EXPECT_LT(r->last_layout().bars[0].scale.min, r->last_layout().bars[0].scale.max);
}

TEST(RendererBadInput, SizesOutOfRangeAreRefused) {
  std::string error;
  EXPECT_EQ(Renderer::Create(0, 360, DefaultFontPath(), &error), nullptr);
  EXPECT_THAT(error, HasSubstr("0x360 is outside 320x180 .. 3840x2160"));
  EXPECT_EQ(Renderer::Create(-640, -360, DefaultFontPath(), &error), nullptr);
  EXPECT_EQ(Renderer::Create(7680, 4320, DefaultFontPath(), &error), nullptr);
  EXPECT_THAT(error, HasSubstr("outside"));
}

TEST(RendererBadInput, OddSizesRender) {
  auto r = MakeRenderer(641, 361);
  Image img;
  ASSERT_EQ(r->Render(test::GoldenScene("flat_grains"), &img), "");
  EXPECT_EQ(img.width, 641);
  EXPECT_EQ(img.height, 361);
}

TEST(RendererBadInput, MissingFontIsAClearError) {
  std::string error;
  EXPECT_EQ(Renderer::Create(640, 360, "/nonexistent/DejaVuSans.ttf", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("cannot open the font '/nonexistent/DejaVuSans.ttf'"));
  EXPECT_THAT(error, HasSubstr("fonts-dejavu-core"));
}

TEST(RendererSizes, SmallestAndLargestRender) {
  for (auto [w, h] : {std::pair{320, 180}, std::pair{3840, 2160}}) {
    auto r = MakeRenderer(w, h);
    ASSERT_TRUE(r);
    Image img;
    ASSERT_EQ(r->Render(test::GoldenScene("chart_16x9"), &img), "");
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.rgba.size(), static_cast<size_t>(w) * h * 4);
  }
}

}  // namespace
}  // namespace furrow
