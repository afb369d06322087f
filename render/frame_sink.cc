#include "render/frame_sink.h"

#include <filesystem>
#include <system_error>

namespace furrow {

FrameSink::~FrameSink() { Close(); }

std::string FrameSink::Open(const FrameSinkOptions& options, int width, int height) {
  if (open_) return "frame sink is already open";
  if (width <= 0 || height <= 0) return "frame sink: frame size must be > 0";
  options_ = options;
  if (options_.queue_depth < 1) options_.queue_depth = 1;
  width_ = width;
  height_ = height;
  submitted_ = 0;
  notice_.clear();
  error_.clear();
  closing_ = false;
  png_ = !options.frames_dir.empty();
  if (png_) {
    std::error_code ec;
    std::filesystem::create_directories(options.frames_dir, ec);
    if (ec) return "cannot create the frames folder " + options.frames_dir + ": " + ec.message();
  }
  if (!options.video_path.empty()) {
    if (!IsFfmpegAvailable(options.video.ffmpeg)) {
      notice_ = FfmpegMissingMessage(options.video.ffmpeg);
    } else if (std::string e = video_.Open(options.video_path, width, height, options.video);
               !e.empty()) {
      return e;
    }
  }
  open_ = true;
  worker_ = std::thread(&FrameSink::Run, this);
  return "";
}

std::string FrameSink::Submit(Image frame, int video_frames) {
  if (!open_) return "frame sink is not open";
  if (frame.width != width_ || frame.height != height_) {
    return "frame sink: frame is " + std::to_string(frame.width) + "x" +
           std::to_string(frame.height) + ", expected " + std::to_string(width_) + "x" +
           std::to_string(height_);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return static_cast<int>(queue_.size()) < options_.queue_depth; });
  if (!error_.empty()) return error_;
  queue_.emplace_back(std::move(frame), video_frames);
  ++submitted_;
  changed_.notify_all();
  return "";
}

void FrameSink::Run() {
  int index = 0;
  for (;;) {
    Image frame;
    int video_frames = 1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // closing and drained
      frame = std::move(queue_.front().first);
      video_frames = queue_.front().second;
      queue_.pop_front();
      changed_.notify_all();
    }
    ++index;
    std::string e;
    if (png_) e = WritePng(frame, FramePath(options_.frames_dir, index), options_.png);
    for (int k = 0; k < video_frames && e.empty() && video_.is_open(); ++k) e = video_.Write(frame);
    if (!e.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error_.empty()) error_ = e;
    }
  }
}

std::string FrameSink::Close() {
  if (!open_) return "";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    changed_.notify_all();
  }
  worker_.join();
  open_ = false;
  const std::string video_error = video_.Close();
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = video_error;
  return error_;
}

}  // namespace furrow
