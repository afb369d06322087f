#include "render/colormap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow {
namespace {

struct Ref {
  int index;  // entry of matplotlib's 256-entry table
  float r, g, b;
};

// Entries of matplotlib's _cm_listed.py that lie between our 33 knots (every 8th entry): the
// linear interpolation between knots must reproduce them to about one 8-bit step. The largest
// error among these is 1.05/255 (magma's blue at entry 4, where the map curves most).
void ExpectMatches(Colormap map, const std::vector<Ref>& refs) {
  for (const Ref& ref : refs) {
    const Rgba c = MapColor(map, ref.index / 255.0);
    EXPECT_NEAR(c.r, ref.r, 1.5 / 255) << ColormapName(map) << " entry " << ref.index;
    EXPECT_NEAR(c.g, ref.g, 1.5 / 255) << ColormapName(map) << " entry " << ref.index;
    EXPECT_NEAR(c.b, ref.b, 1.5 / 255) << ColormapName(map) << " entry " << ref.index;
  }
}

TEST(Colormap, ViridisMatchesMatplotlib) {
  ExpectMatches(Colormap::kViridis, {{0, 0.267004f, 0.004874f, 0.329415f},
                                     {4, 0.272594f, 0.025563f, 0.353093f},
                                     {100, 0.166617f, 0.463708f, 0.558119f},
                                     {230, 0.741388f, 0.873449f, 0.149561f},
                                     {255, 0.993248f, 0.906157f, 0.143936f}});
}

TEST(Colormap, MagmaMatchesMatplotlib) {
  ExpectMatches(Colormap::kMagma, {{0, 0.001462f, 0.000466f, 0.013866f},
                                   {4, 0.005950f, 0.004843f, 0.037130f},
                                   {100, 0.537755f, 0.156894f, 0.506551f},
                                   {180, 0.969680f, 0.446936f, 0.360311f},
                                   {255, 0.987053f, 0.991438f, 0.749504f}});
}

TEST(Colormap, CividisMatchesMatplotlib) {
  ExpectMatches(Colormap::kCividis, {{0, 0.0f, 0.135112f, 0.304751f},
                                     {4, 0.0f, 0.146877f, 0.330479f},
                                     {100, 0.394568f, 0.406236f, 0.438986f},
                                     {180, 0.687957f, 0.641966f, 0.442886f},
                                     {255, 0.995737f, 0.909344f, 0.217772f}});
}

// Moreland (2009), Table: the cool-warm map runs from (59, 76, 192) through (221, 221, 221)
// to (180, 4, 38).
TEST(Colormap, DivergingIsMorelandsCoolWarm) {
  auto expect_rgb = [](double t, int r, int g, int b) {
    const Rgba c = MapColor(Colormap::kDiverging, t);
    EXPECT_NEAR(c.r * 255, r, 1.5) << t;
    EXPECT_NEAR(c.g * 255, g, 1.5) << t;
    EXPECT_NEAR(c.b * 255, b, 1.5) << t;
  };
  expect_rgb(0.0, 59, 76, 192);
  expect_rgb(0.5, 221, 221, 221);
  expect_rgb(1.0, 180, 4, 38);
}

double Luminance(const Rgba& c) {
  auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}

// What makes the sequential maps perceptual for a reader: lightness never goes back.
TEST(Colormap, SequentialMapsGetLighterMonotonically) {
  for (Colormap map : {Colormap::kViridis, Colormap::kMagma, Colormap::kCividis}) {
    double last = -1.0;
    for (int k = 0; k <= 64; ++k) {
      const double y = Luminance(MapColor(map, k / 64.0));
      EXPECT_GT(y, last) << ColormapName(map) << " at " << k / 64.0;
      last = y;
    }
  }
}

// A diverging map is lightest in the middle and symmetric in lightness about it.
TEST(Colormap, DivergingIsLightestInTheMiddle) {
  const double mid = Luminance(MapColor(Colormap::kDiverging, 0.5));
  for (double t : {0.0, 0.1, 0.25, 0.4, 0.6, 0.75, 0.9, 1.0}) {
    EXPECT_LT(Luminance(MapColor(Colormap::kDiverging, t)), mid) << t;
  }
}

TEST(Colormap, OutOfRangeAndNanClamp) {
  const Rgba lo = MapColor(Colormap::kViridis, 0.0), hi = MapColor(Colormap::kViridis, 1.0);
  EXPECT_EQ(MapColor(Colormap::kViridis, -3.0).g, lo.g);
  EXPECT_EQ(MapColor(Colormap::kViridis, 7.0).g, hi.g);
  EXPECT_EQ(MapColor(Colormap::kViridis, NAN).g, lo.g);
}

TEST(Colormap, ParseNames) {
  Colormap m = Colormap::kViridis;
  EXPECT_TRUE(ParseColormap("magma", &m));
  EXPECT_EQ(m, Colormap::kMagma);
  EXPECT_TRUE(ParseColormap("coolwarm", &m));
  EXPECT_EQ(m, Colormap::kDiverging);
  EXPECT_FALSE(ParseColormap("jet", &m));
  EXPECT_EQ(m, Colormap::kDiverging);  // unchanged
  for (Colormap c : {Colormap::kViridis, Colormap::kMagma, Colormap::kCividis, Colormap::kDiverging}) {
    EXPECT_TRUE(ParseColormap(ColormapName(c), &m));
    EXPECT_EQ(m, c);
  }
}

TEST(ScalePosition, LinearAndLog) {
  ColorScale lin{Colormap::kViridis, 2.0, 7.0, false, "", ""};
  EXPECT_DOUBLE_EQ(ScalePosition(lin, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(ScalePosition(lin, 7.0), 1.0);
  EXPECT_DOUBLE_EQ(ScalePosition(lin, 4.5), 0.5);
  EXPECT_DOUBLE_EQ(ScalePosition(lin, -100.0), 0.0);
  EXPECT_DOUBLE_EQ(ScalePosition(lin, 100.0), 1.0);
  EXPECT_TRUE(std::isnan(ScalePosition(lin, NAN)));
  ColorScale log{Colormap::kMagma, 1e-5, 1e-1, true, "", ""};
  EXPECT_NEAR(ScalePosition(log, 1e-3), 0.5, 1e-12);
  EXPECT_NEAR(ScalePosition(log, 1e-4), 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(ScalePosition(log, 0.0), 0.0);   // below the range
  EXPECT_DOUBLE_EQ(ScalePosition(log, -1.0), 0.0);
}

}  // namespace
}  // namespace furrow
