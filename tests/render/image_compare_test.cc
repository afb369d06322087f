#include "render/image_compare.h"

#include <gtest/gtest.h>

namespace furrow {
namespace {

Image Flat(int w, int h, uint8_t v) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<size_t>(w) * h * 4, v);
  return img;
}

TEST(CompareImages, IdenticalAndSizeMismatch) {
  const Image a = Flat(100, 100, 50);
  EXPECT_TRUE(CompareImages(a, a).identical);
  EXPECT_TRUE(Matches(CompareImages(a, a)));
  const ImageDiff d = CompareImages(a, Flat(100, 99, 50));
  EXPECT_FALSE(d.same_size);
  EXPECT_FALSE(Matches(d));
}

TEST(CompareImages, ToleranceBoundaries) {
  const Image a = Flat(100, 100, 50);  // 10,000 pixels: 0.1 % = 10 pixels
  Image b = a;
  for (int i = 0; i < 10; ++i) b.rgba[i * 4] = 60;  // 10 px off by 10/255
  ImageDiff d = CompareImages(b, a);
  EXPECT_EQ(d.differing_pixels, 10);
  EXPECT_EQ(d.max_channel_delta, 10);
  EXPECT_TRUE(Matches(d));
  b.rgba[10 * 4] = 60;  // the 11th: above 0.1 %
  EXPECT_FALSE(Matches(CompareImages(b, a)));

  Image c = a;
  c.rgba[0] = 50 + 33;  // one pixel beyond 32/255
  d = CompareImages(c, a);
  EXPECT_EQ(d.differing_pixels, 1);
  EXPECT_FALSE(Matches(d));

  Image e = a;  // every channel off by 2: no pixel "differs", but RMS is 2 > 1
  for (uint8_t& v : e.rgba) v = 52;
  d = CompareImages(e, a);
  EXPECT_EQ(d.differing_pixels, 0);
  EXPECT_NEAR(d.rms, 2.0, 1e-12);
  EXPECT_FALSE(Matches(d));
}

TEST(DifferenceImage, MarksDifferingPixelsRed) {
  const Image a = Flat(4, 4, 100);
  Image b = a;
  b.rgba[5 * 4 + 1] = 200;
  const Image d = DifferenceImage(b, a);
  ASSERT_EQ(d.width, 4);
  EXPECT_GT(d.Pixel(1, 1)[0], 200);
  EXPECT_EQ(d.Pixel(1, 1)[1], 0);
  EXPECT_EQ(d.Pixel(0, 0)[0], d.Pixel(0, 0)[1]);  // grey where equal
}

}  // namespace
}  // namespace furrow
