#include "render/video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include "render/png_io.h"

namespace furrow {
namespace {

using testing::HasSubstr;

std::filesystem::path TempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("furrow_video_" + std::to_string(getpid()) + "_" +
                    testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

Image Frame(int w, int h, int k) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.Pixel(x, y);
      p[0] = static_cast<uint8_t>(x + 8 * k);
      p[1] = static_cast<uint8_t>(y);
      p[2] = 128;
      p[3] = 255;
    }
  }
  return img;
}

// Width x height of the first video stream, via ffprobe ("" when ffprobe is not installed).
std::string ProbeSize(const std::string& path) {
  if (!IsFfmpegAvailable("ffprobe")) return "";
  const std::string cmd = "ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,width,height,pix_fmt -of csv=p=0 '" + path + "'";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[256] = {0};
  if (p) {
    if (!std::fgets(buf, sizeof buf, p)) buf[0] = 0;
    pclose(p);
  }
  std::string s = buf;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST(Video, FramePaths) {
  EXPECT_EQ(FramePath("out/frames", 1), "out/frames/00001.png");
  EXPECT_EQ(FramePath("", 123), "00123.png");
}

TEST(Video, MissingFfmpegGivesOneClearLine) {
  EXPECT_FALSE(IsFfmpegAvailable("/nonexistent/ffmpeg"));
  EXPECT_FALSE(IsFfmpegAvailable("furrow-no-such-program"));
  VideoOptions o;
  o.ffmpeg = "/nonexistent/ffmpeg";
  VideoEncoder enc;
  const std::string e = enc.Open((TempDir() / "v.mp4").string(), 320, 180, o);
  EXPECT_THAT(e, HasSubstr("no video: '/nonexistent/ffmpeg' was not found"));
  EXPECT_THAT(e, HasSubstr("PNG frames are kept"));
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_FALSE(enc.is_open());
  EXPECT_THAT(enc.Write(Frame(320, 180, 0)), HasSubstr("not open"));
  EXPECT_THAT(EncodePngSequence(TempDir().string(), "x.mp4", o), HasSubstr("was not found"));
}

TEST(Video, FfmpegThatDiesIsAnErrorNotACrash) {
  // /bin/false exits at once: writing into its closed pipe must not raise SIGPIPE.
  VideoOptions o;
  o.ffmpeg = "/bin/false";
  VideoEncoder enc;
  ASSERT_EQ(enc.Open((TempDir() / "v.mp4").string(), 320, 180, o), "");
  std::string e;
  for (int k = 0; k < 20 && e.empty(); ++k) e = enc.Write(Frame(320, 180, k));
  EXPECT_THAT(e, HasSubstr("writing to ffmpeg failed"));
  EXPECT_FALSE(enc.is_open());
}

TEST(Video, MissingFolderIsNamed) {
  if (!IsFfmpegAvailable()) GTEST_SKIP() << FfmpegMissingMessage();
  VideoEncoder enc;
  EXPECT_THAT(enc.Open("/nonexistent/dir/v.mp4", 320, 180),
              HasSubstr("the folder /nonexistent/dir does not exist"));
  EXPECT_FALSE(enc.is_open());
}

TEST(Video, PipesFramesIntoAnMp4) {
  if (!IsFfmpegAvailable()) GTEST_SKIP() << FfmpegMissingMessage();
  const std::string path = (TempDir() / "piped.mp4").string();
  VideoEncoder enc;
  ASSERT_EQ(enc.Open(path, 320, 180), "");
  for (int k = 0; k < 10; ++k) ASSERT_EQ(enc.Write(Frame(320, 180, k)), "");
  EXPECT_THAT(enc.Write(Frame(322, 180, 0)), HasSubstr("frame is 322x180, the video 320x180"));
  EXPECT_EQ(enc.Close(), "");
  EXPECT_EQ(enc.frames_written(), 10);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  const std::string probe = ProbeSize(path);
  if (!probe.empty()) {
    EXPECT_EQ(probe, "h264,320,180,yuv420p");
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".ffmpeg.log"));  // removed after success
  std::filesystem::remove_all(TempDir());
}

TEST(Video, OddSizesArePaddedToEven) {
  if (!IsFfmpegAvailable()) GTEST_SKIP() << FfmpegMissingMessage();
  const std::string path = (TempDir() / "odd.mp4").string();
  VideoEncoder enc;
  ASSERT_EQ(enc.Open(path, 321, 181), "");
  for (int k = 0; k < 3; ++k) ASSERT_EQ(enc.Write(Frame(321, 181, k)), "");
  ASSERT_EQ(enc.Close(), "");
  const std::string probe = ProbeSize(path);
  if (!probe.empty()) {
    EXPECT_EQ(probe, "h264,322,182,yuv420p");
  }
  std::filesystem::remove_all(TempDir());
}

TEST(Video, EncodesAPngSequence) {
  if (!IsFfmpegAvailable()) GTEST_SKIP() << FfmpegMissingMessage();
  const auto dir = TempDir();
  EXPECT_THAT(EncodePngSequence((dir / "frames").string(), (dir / "x.mp4").string()),
              HasSubstr("no frames"));
  std::filesystem::create_directories(dir / "frames");
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(WritePng(Frame(320, 180, k), FramePath((dir / "frames").string(), k)), "");
  }
  const std::string path = (dir / "seq.mp4").string();
  ASSERT_EQ(EncodePngSequence((dir / "frames").string(), path), "");
  const std::string probe = ProbeSize(path);
  if (!probe.empty()) {
    EXPECT_EQ(probe, "h264,320,180,yuv420p");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace furrow
