// The picture's choices from the command line (issue 8, item 15): layers and sizes.
#include "app/render_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace furrow {
namespace {

using ::testing::HasSubstr;

TEST(RenderModelTest, LayersAreKnownAndGivenOnce) {
  std::string error;
  EXPECT_EQ(ParseLayers({"grains", "walls"}, &error), kLayerGrains | kLayerWalls);
  EXPECT_FALSE(ParseLayers({"bogus"}, &error));
  EXPECT_THAT(error, HasSubstr("unknown layer \"bogus\"; allowed: grains, walls"));
  EXPECT_FALSE(ParseLayers({"grains", "grains"}, &error));
  EXPECT_THAT(error, HasSubstr("layer \"grains\" is given twice"));
  EXPECT_FALSE(ParseLayers({}, &error));
  EXPECT_THAT(error, HasSubstr("no layer given"));
}

TEST(RenderModelTest, SizesAreWxHInTheSchemasRangeAndEven) {
  int w = 0, h = 0;
  std::string error;
  ASSERT_TRUE(ParseRenderSize("1920x1080", &w, &h, &error)) << error;
  EXPECT_EQ(w, 1920);
  EXPECT_EQ(h, 1080);
  for (const char* bad : {"1920x1080x5", "1920", "x1080", "1920x", "-2x1080", "1920 x1080",
                          "99999999999999999999x1080", "100x1080", "1921x1080", "1920x99999"}) {
    EXPECT_FALSE(ParseRenderSize(bad, &w, &h, &error)) << bad;
    EXPECT_THAT(error, HasSubstr("allowed: 320 <= width <= 3840")) << bad;
    EXPECT_THAT(error, ::testing::Not(HasSubstr("-1x"))) << bad;
  }
  EXPECT_FALSE(ParseRenderSize("99999999999999999999x1080", &w, &h, &error));
  EXPECT_THAT(error, HasSubstr("width 99999999999999999999 is out of range"));
  EXPECT_FALSE(ParseRenderSize("1921x1080", &w, &h, &error));
  EXPECT_THAT(error, HasSubstr("width 1921 is odd"));
}

}  // namespace
}  // namespace furrow
