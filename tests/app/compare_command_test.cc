// furrow compare through the binary: identical pictures, slightly different ones within
// the golden tests' tolerance, clearly different ones (exit 1, a difference image), and
// bad input (exit 2: a missing file, not a PNG, different sizes), for files and folders.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/image.h"
#include "render/png_io.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using testing_support::Furrow;
using Result = testing_support::ShellResult;

// A smooth 80 x 60 picture.
Image Gradient(int w = 80, int h = 60) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.Pixel(x, y);
      p[0] = uint8_t(3 * x);
      p[1] = uint8_t(4 * y);
      p[2] = 128;
      p[3] = 255;
    }
  }
  return img;
}

class CompareCommandTest : public testing_support::TestFolder {
 protected:
  void SetUp() override {
    TestFolder::SetUp();
    fs::create_directories(dir_ / "actual");
    fs::create_directories(dir_ / "golden");
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const Image& img, const std::string& name) const {
    ASSERT_EQ(WritePng(img, Path(name)), "");
  }
};

TEST_F(CompareCommandTest, IdenticalPicturesMatch) {
  Write(Gradient(), "actual/a.png");
  Write(Gradient(), "golden/a.png");
  const Result r = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("identical  a.png"));
  EXPECT_THAT(r.output, HasSubstr("1 image: 1 identical, 0 within tolerance, 0 differ"));
}

TEST_F(CompareCommandTest, SlightlyDifferentPicturesAreWithinTolerance) {
  Image near = Gradient();
  for (int x = 0; x < 4; ++x) near.Pixel(10 + x, 20)[0] += 12;  // 4 of 4800 px by 12/255
  Write(near, "actual/a.png");
  Write(Gradient(), "golden/a.png");
  const Result r = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("within     a.png  4 px (0.083 %) differ by > 2/255, max 12/255"));
  EXPECT_FALSE(fs::exists(Path("actual/a.diff.png")));
  // The same pair with stricter settings, each option on its own.
  for (const char* strict :
       {"--tolerance exact", "--max-delta 10", "--max-off-percent 0.05", "--max-rms 0.1"}) {
    SCOPED_TRACE(strict);
    const Result s = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png") + " " +
                            strict + " --diff-dir " + Path("diffs"));
    EXPECT_EQ(s.code, 1) << s.output;
    EXPECT_THAT(s.output, HasSubstr("DIFFERS    a.png"));
  }
  // A looser threshold: the 4 pixels no longer count as off.
  const Result loose = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png") +
                              " --pixel-threshold 12");
  EXPECT_THAT(loose.output, HasSubstr("0 px (0.000 %) differ by > 12/255"));
}

TEST_F(CompareCommandTest, ClearlyDifferentPicturesFailWithADifferenceImage) {
  Image far = Gradient();
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) far.Pixel(30 + x, 30 + y)[1] = 0;
  }
  Write(far, "actual/a.png");
  Write(Gradient(), "golden/a.png");
  Result r = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("DIFFERS    a.png  100 px (2.083 %) differ by > 2/255"));
  EXPECT_THAT(r.output, HasSubstr("(tolerance: at most 0.100 % of pixels off by > 2/255"));
  EXPECT_THAT(r.output, HasSubstr("difference: " + Path("actual/a.diff.png")));
  Image diff;
  ASSERT_EQ(ReadPng(Path("actual/a.diff.png"), &diff), "");
  EXPECT_GT(diff.Pixel(35, 35)[0], 128);  // red where they differ
  EXPECT_EQ(diff.Pixel(35, 35)[1], 0);
  // Or into a folder of their own.
  r = Furrow("compare " + Path("actual/a.png") + " " + Path("golden/a.png") + " --diff-dir " +
             Path("diffs"));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(fs::exists(Path("diffs/a.diff.png")));
}

TEST_F(CompareCommandTest, FoldersPairByNameAndSayWhatFailed) {
  Write(Gradient(), "actual/00001.png");
  Write(Gradient(), "golden/00001.png");
  Image far = Gradient();
  for (uint8_t& v : far.rgba) v = 255 - v;
  Write(far, "actual/00002.png");
  Write(Gradient(), "golden/00002.png");
  Write(Gradient(), "actual/00003.png");  // no golden: not compared
  Result r = Furrow("compare " + Path("actual") + " " + Path("golden"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("identical  00001.png\nDIFFERS    00002.png"));
  EXPECT_THAT(r.output, Not(HasSubstr("00003.png")));
  EXPECT_THAT(r.output, HasSubstr("2 images: 1 identical, 0 within tolerance, 1 differs"));
  // A file against a folder of goldens: the golden of the same name.
  r = Furrow("compare " + Path("actual/00001.png") + " " + Path("golden"));
  EXPECT_EQ(r.code, 0) << r.output;
  // The difference images of a first comparison are not goldens of a second (and a golden
  // without its picture is bad input).
  r = Furrow("compare " + Path("golden") + " " + Path("actual"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 images"));
  EXPECT_THAT(r.output, Not(HasSubstr("diff.png  ")));
}

TEST_F(CompareCommandTest, BadInputIsExitTwoNamingTheFile) {
  Write(Gradient(), "actual/a.png");
  Write(Gradient(90, 60), "golden/a.png");
  {
    std::ofstream text(Path("golden/b.png"));
    text << "not a picture\n";
  }
  Write(Gradient(), "actual/b.png");
  Write(Gradient(), "golden/c.png");  // no actual c.png
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {Path("actual/a.png") + " " + Path("golden/a.png"),
       "BAD INPUT  a.png  " + Path("actual/a.png") + " is 80x60, " + Path("golden/a.png") +
           " is 90x60: pictures of different sizes are not compared"},
      {Path("actual/b.png") + " " + Path("golden/b.png"),
       "BAD INPUT  b.png  cannot read " + Path("golden/b.png") + ": not a PNG file"},
      {Path("actual/c.png") + " " + Path("golden/c.png"),
       "furrow: " + Path("actual/c.png") + ": no such file or folder"},
      {Path("actual") + " " + Path("golden"),
       "BAD INPUT  c.png  " + Path("actual/c.png") + ": no such file (nothing rendered)"},
      {Path("actual") + " " + Path("empty"), "furrow: " + Path("empty") + ": no such file"},
      {Path("actual") + " " + Path("golden/c.png"), "is a folder and"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Result r = Furrow("compare " + c.args);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message));
  }
  fs::create_directories(Path("empty"));
  const Result r = Furrow("compare " + Path("actual") + " " + Path("empty"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr(Path("empty") + ": no PNG files to compare with"));
  EXPECT_EQ(Furrow("compare " + Path("actual/a.png")).code, 2);  // one path only
}

}  // namespace
}  // namespace furrow
