// MP4 (H.264, yuv420p) by piping raw RGBA frames into the ffmpeg program, or by encoding a
// folder of PNG frames. No libav* linking: ffmpeg is found on PATH at run time, and when it is
// missing the caller gets a one-line message and keeps the PNG frames.
#pragma once

#include <cstdio>
#include <string>
#include <sys/types.h>

#include "render/image.h"

namespace furrow {

// True when `program` (a name looked up on PATH, or a path) is an executable file.
bool IsFfmpegAvailable(const std::string& program = "ffmpeg");

// The line to print when ffmpeg is missing.
std::string FfmpegMissingMessage(const std::string& program = "ffmpeg");

struct VideoOptions {
  int fps = 30;
  int crf = 20;                       // x264 quality: lower is better and bigger
  std::string preset = "veryfast";    // x264 speed/size trade
  std::string ffmpeg = "ffmpeg";      // program name or path
};

// frames/00001.png, frames/00002.png, ...: the name of frame `index` (1-based) in `dir`.
std::string FramePath(const std::string& dir, int index);

class VideoEncoder {
 public:
  VideoEncoder() = default;
  ~VideoEncoder();  // closes (finishes the file) if still open
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Starts ffmpeg writing `path` for width x height frames. Odd sizes are padded by one
  // pixel of black (x264 + yuv420p need even sizes). "" or a message (ffmpeg missing, ...).
  std::string Open(const std::string& path, int width, int height,
                   const VideoOptions& options = VideoOptions());
  // Sends one frame (same size as opened). "" or a message (e.g. ffmpeg exited).
  std::string Write(const Image& frame);
  // Ends the stream and waits for ffmpeg. "" or a message with the end of ffmpeg's log.
  std::string Close();
  bool is_open() const { return pid_ > 0; }
  int frames_written() const { return frames_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;  // write end of ffmpeg's stdin
  int width_ = 0, height_ = 0, frames_ = 0;
  std::string path_, log_path_;
};

// Encodes dir/00001.png, dir/00002.png, ... into an MP4 at `path`. "" or a message.
std::string EncodePngSequence(const std::string& dir, const std::string& path,
                              const VideoOptions& options = VideoOptions());

}  // namespace furrow
