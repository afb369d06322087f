#include "render/frame_sink.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

namespace furrow {
namespace {

using testing::HasSubstr;

std::filesystem::path TempDir() {
  return std::filesystem::temp_directory_path() /
         ("furrow_sink_" + std::to_string(getpid()) + "_" +
          testing::UnitTest::GetInstance()->current_test_info()->name());
}

Image Gray(int w, int h, uint8_t v) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<size_t>(w) * h * 4, v);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

TEST(FrameSink, WritesNumberedPngsInOrder) {
  const auto dir = TempDir();
  FrameSink sink;
  FrameSinkOptions o;
  o.frames_dir = (dir / "frames").string();
  o.queue_depth = 1;  // Submit blocks on the worker: order and completeness still hold
  ASSERT_EQ(sink.Open(o, 320, 180), "");
  for (int k = 0; k < 6; ++k) ASSERT_EQ(sink.Submit(Gray(320, 180, static_cast<uint8_t>(40 * k))), "");
  EXPECT_THAT(sink.Submit(Gray(100, 100, 0)), HasSubstr("expected 320x180"));
  ASSERT_EQ(sink.Close(), "");
  EXPECT_EQ(sink.frames_submitted(), 6);
  for (int k = 0; k < 6; ++k) {
    Image back;
    ASSERT_EQ(ReadPng(FramePath(o.frames_dir, k + 1), &back), "");
    EXPECT_EQ(back.rgba[0], 40 * k) << "frame " << k + 1;
  }
  EXPECT_FALSE(std::filesystem::exists(FramePath(o.frames_dir, 7)));
  std::filesystem::remove_all(dir);
}

TEST(FrameSink, WithoutFfmpegKeepsTheFramesAndSaysSo) {
  const auto dir = TempDir();
  FrameSink sink;
  FrameSinkOptions o;
  o.frames_dir = (dir / "frames").string();
  o.video_path = (dir / "video.mp4").string();
  o.video.ffmpeg = "/nonexistent/ffmpeg";
  ASSERT_EQ(sink.Open(o, 320, 180), "");
  EXPECT_THAT(sink.notice(), HasSubstr("was not found"));
  for (int k = 0; k < 3; ++k) ASSERT_EQ(sink.Submit(Gray(320, 180, 9)), "");
  EXPECT_EQ(sink.Close(), "");
  EXPECT_TRUE(std::filesystem::exists(FramePath(o.frames_dir, 3)));
  EXPECT_FALSE(std::filesystem::exists(o.video_path));
  std::filesystem::remove_all(dir);
}

TEST(FrameSink, PipesTheVideoToo) {
  if (!IsFfmpegAvailable()) GTEST_SKIP() << FfmpegMissingMessage();
  const auto dir = TempDir();
  std::filesystem::create_directories(dir);
  FrameSink sink;
  FrameSinkOptions o;
  o.video_path = (dir / "video.mp4").string();  // no PNGs, video only
  ASSERT_EQ(sink.Open(o, 320, 180), "");
  EXPECT_EQ(sink.notice(), "");
  for (int k = 0; k < 8; ++k) ASSERT_EQ(sink.Submit(Gray(320, 180, static_cast<uint8_t>(20 * k))), "");
  ASSERT_EQ(sink.Close(), "");
  EXPECT_GT(std::filesystem::file_size(o.video_path), 500u);
  std::filesystem::remove_all(dir);
}

TEST(FrameSink, BadFolderIsAnError) {
  FrameSink sink;
  FrameSinkOptions o;
  o.frames_dir = "/proc/furrow/frames";
  EXPECT_THAT(sink.Open(o, 320, 180), HasSubstr("cannot create the frames folder"));
  EXPECT_THAT(sink.Submit(Gray(320, 180, 0)), HasSubstr("not open"));
}

}  // namespace
}  // namespace furrow
