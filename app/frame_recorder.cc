#include "app/frame_recorder.h"

#include <cmath>

#include "render/png_io.h"

namespace furrow {

FrameRecorder::FrameRecorder(const RenderModel& render, const std::string& out_dir)
    : render_(render), out_dir_(out_dir) {
  renderer_ = Renderer::Create(render.width, render.height, DefaultFontPath(), &error_);
  if (!renderer_) return;
  FrameSinkOptions options;
  options.frames_dir = out_dir + "/frames";
  if (render.video) options.video_path = out_dir + "/video.mp4";
  options.video.fps = int(std::lround(render.video_fps));
  error_ = sink_.Open(options, render.width, render.height);
}

FrameRecorder::~FrameRecorder() { Close(); }

bool FrameRecorder::Due(double plate_displacement, double time) {
  if (!ok()) return false;
  // Frames per mm of travel, or per second of simulated time.
  const double clock = render_.frames_per_mm > 0.0
                           ? 1e3 * plate_displacement * render_.frames_per_mm
                           : time * render_.frames_per_second;
  if (clock + 1e-9 < next_due_) return false;
  next_due_ = std::floor(clock + 1e-9) + 1.0;
  return true;
}

void FrameRecorder::Record(const Frame& frame) {
  if (!ok()) return;
  Image image;
  if (std::string e = renderer_->Render(frame, &image); !e.empty()) {
    error_ = "frame " + std::to_string(frames_ + 1) + ": " + e;
    return;
  }
  if (std::string e = sink_.Submit(std::move(image)); !e.empty()) error_ = e;
  ++frames_;
}

std::string FrameRecorder::RenderPng(const Frame& frame, const std::string& path) {
  if (!renderer_) return error_;
  Image image;
  if (std::string e = renderer_->Render(frame, &image); !e.empty()) return e;
  return WritePng(image, path);
}

std::string FrameRecorder::Close() {
  if (closed_) return "";
  closed_ = true;
  if (!renderer_) return "no frames: " + error_;
  if (const std::string e = sink_.Close(); !e.empty() && error_.empty()) error_ = e;
  if (!error_.empty()) return "frames: " + error_;
  std::string line = std::to_string(frames_) + " frames in " + out_dir_ + "/frames/";
  if (render_.video)
    line += notice().empty() ? ", video " + out_dir_ + "/video.mp4" : "; " + notice();
  return line;
}

}  // namespace furrow
