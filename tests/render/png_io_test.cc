#include "render/png_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace furrow {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("furrow_png_" + std::to_string(getpid()) + "_" + name))
      .string();
}

Image Pattern(int w, int h, bool opaque) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.Pixel(x, y);
      p[0] = static_cast<uint8_t>(x * 7 + y);
      p[1] = static_cast<uint8_t>(y * 13);
      p[2] = static_cast<uint8_t>((x ^ y) * 3);
      p[3] = opaque ? 255 : static_cast<uint8_t>(x + y);
    }
  }
  return img;
}

TEST(Png, RoundTripsOpaqueAndTranslucent) {
  for (bool opaque : {true, false}) {
    for (int level : {0, 1, 6, 9}) {
      const Image img = Pattern(37, 21, opaque);
      const std::string path = TempPath("rt.png");
      PngOptions o;
      o.compression_level = level;
      ASSERT_EQ(WritePng(img, path, o), "");
      Image back;
      ASSERT_EQ(ReadPng(path, &back), "");
      EXPECT_EQ(back.width, 37);
      EXPECT_EQ(back.height, 21);
      EXPECT_TRUE(back.rgba == img.rgba) << "opaque " << opaque << " level " << level;
      std::remove(path.c_str());
    }
  }
}

TEST(Png, OpaqueImagesAreWrittenAsRgb) {
  const std::string path = TempPath("rgb.png");
  ASSERT_EQ(WritePng(Pattern(8, 8, true), path), "");
  std::ifstream in(path, std::ios::binary);
  char header[26];
  in.read(header, sizeof header);
  EXPECT_EQ(header[25], 2);  // IHDR colour type 2 = RGB (6 would be RGBA)
  std::remove(path.c_str());
}

TEST(Png, ErrorsNameThePath) {
  Image empty;
  EXPECT_THAT(WritePng(empty, TempPath("e.png")), testing::HasSubstr("empty"));
  EXPECT_THAT(WritePng(Pattern(4, 4, true), "/nonexistent/dir/x.png"),
              testing::HasSubstr("cannot write /nonexistent/dir/x.png"));
  Image img;
  EXPECT_THAT(ReadPng("/nonexistent.png", &img), testing::HasSubstr("cannot read /nonexistent.png"));
  const std::string path = TempPath("notpng.png");
  std::ofstream(path) << "hello";
  EXPECT_THAT(ReadPng(path, &img), testing::HasSubstr("not a PNG"));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace furrow
