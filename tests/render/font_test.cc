#include "render/font.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "render/renderer.h"

namespace furrow {
namespace {

TEST(DecodeUtf8, AsciiGreekAndSuperscripts) {
  EXPECT_THAT(DecodeUtf8("A\u00b5\u03b8\u207b\u00b3"),
              testing::ElementsAre(0x41u, 0xB5u, 0x3B8u, 0x207Bu, 0xB3u));
  EXPECT_THAT(DecodeUtf8("\U0001F600"), testing::ElementsAre(0x1F600u));
}

TEST(DecodeUtf8, MalformedBytesBecomeReplacementCharacters) {
  EXPECT_THAT(DecodeUtf8(std::string("a\xff" "b")), testing::ElementsAre(0x61u, 0xFFFDu, 0x62u));
  // Truncated two-byte sequence at the end: never reads past it.
  EXPECT_THAT(DecodeUtf8(std::string("a\xc3")), testing::ElementsAre(0x61u, 0xFFFDu));
  EXPECT_THAT(DecodeUtf8(std::string("\xe2\x82")), testing::ElementsAre(0xFFFDu, 0xFFFDu));
  EXPECT_TRUE(DecodeUtf8("").empty());
}

TEST(Font, MissingFileIsAClearError) {
  std::string error;
  EXPECT_EQ(Font::Open("/nonexistent.ttf", &error), nullptr);
  EXPECT_THAT(error, testing::HasSubstr("cannot open the font '/nonexistent.ttf'"));
  EXPECT_EQ(Font::Open("", &error), nullptr);
}

TEST(Font, MeasuresAndRasterises) {
  std::string error;
  auto font = Font::Open(DefaultFontPath(), &error);
  ASSERT_TRUE(font) << error;
  // Proportional font: "W" is wider than "i"; widths add up; doubling the size about doubles it.
  const int wide = font->Measure("W", 20), narrow = font->Measure("i", 20);
  EXPECT_GT(wide, narrow);
  EXPECT_EQ(font->Measure("Wi", 20), wide + narrow + font->Kerning('W', 'i', 20));
  // DejaVu Sans kerns "AV" and "Te" (FreeType: -3 and -7 px at 40 px).
  EXPECT_LT(font->Kerning('A', 'V', 40), 0);
  EXPECT_LT(font->Kerning('T', 'e', 40), 0);
  EXPECT_EQ(font->Measure("AV", 40), font->Measure("A", 40) + font->Measure("V", 40) + font->Kerning('A', 'V', 40));
  EXPECT_NEAR(font->Measure("drag = 123.4 N/m", 40), 2 * font->Measure("drag = 123.4 N/m", 20), 6);
  // DejaVu Sans has the Greek and micro sign glyphs (not an empty box of zero advance).
  const Font::Glyph* mu = font->Get(0x3BC, 20);
  ASSERT_NE(mu, nullptr);
  EXPECT_GT(mu->width, 0);
  EXPECT_GT(mu->advance, 0);
  EXPECT_GT(font->Ascent(20), 10);
  EXPECT_GT(font->Descent(20), 0);
  const uint64_t generation = font->generation();
  font->Get(0x3BC, 20);  // cached: nothing new in the atlas
  EXPECT_EQ(font->generation(), generation);
}

}  // namespace
}  // namespace furrow
