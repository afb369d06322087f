// Where a run's frames go: PNG files frames/00001.png, ... and/or an MP4 piped into ffmpeg,
// written by a background thread so that the simulation does not wait for PNG encoding (it
// waits only when `queue_depth` frames are already pending).
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "render/image.h"
#include "render/png_io.h"
#include "render/video.h"

namespace furrow {

struct FrameSinkOptions {
  std::string frames_dir;  // PNG frames go here (created); "" = no PNG frames
  PngOptions png;
  std::string video_path;  // MP4 piped into ffmpeg; "" = no video
  VideoOptions video;
  int queue_depth = 3;  // frames held before Submit() blocks (each 8 MB at 1920x1080)
};

class FrameSink {
 public:
  FrameSink() = default;
  ~FrameSink();  // Close()s
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  // Starts writing width x height frames. "" or an error (folder cannot be made, ...). A video
  // without ffmpeg is not an error: the PNG frames are still written and notice() says so.
  std::string Open(const FrameSinkOptions& options, int width, int height);
  // Queues the frame (moved): one PNG, and `video_frames` frames of video (a still held
  // at the end of a video is one PNG and several video frames). Returns the first write
  // error so far, "" while all is well.
  std::string Submit(Image frame, int video_frames = 1);
  // Writes what is queued, finishes the video. "" or the first error.
  std::string Close();

  // One line for the user, e.g. that ffmpeg is missing and only the frames were written.
  const std::string& notice() const { return notice_; }
  int frames_submitted() const { return submitted_; }

 private:
  void Run();

  FrameSinkOptions options_;
  int width_ = 0, height_ = 0, submitted_ = 0;
  bool open_ = false, png_ = false, closing_ = false;
  std::string notice_;
  VideoEncoder video_;
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<Image, int>> queue_;  // frames and their video frame counts
  std::string error_;                        // first error of the worker, under mutex_
};

}  // namespace furrow
