#include "app/frame_recorder.h"

#include <cmath>

#include "render/png_io.h"

namespace furrow {

FrameRecorder::FrameRecorder(const RenderModel& render, const std::string& out_dir,
                             const FrameSchedule& schedule)
    : render_(render), schedule_(schedule), out_dir_(out_dir) {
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
  const double clock = schedule_.Clock(plate_displacement, time);
  if (clock + 1e-9 < next_due_) return false;
  next_due_ = std::floor(clock + 1e-9) + 1.0;
  return true;
}

void FrameRecorder::Submit(Image image, int video_frames) {
  if (std::string e = sink_.Submit(std::move(image), video_frames); !e.empty()) error_ = e;
  ++frames_;
}

void FrameRecorder::Record(const Frame& frame) {
  if (!ok()) return;
  Image image;
  if (std::string e = renderer_->Render(frame, &image); !e.empty()) {
    error_ = "frame " + std::to_string(frames_ + 1) + ": " + e;
    return;
  }
  Submit(std::move(image), 1);
}

void FrameRecorder::Record(const Canvas& canvas) {
  if (!ok()) return;
  Image image;
  if (std::string e = renderer_->Render(canvas, &image); !e.empty()) {
    error_ = "frame " + std::to_string(frames_ + 1) + ": " + e;
    return;
  }
  Submit(std::move(image), 1);
}

std::string FrameRecorder::Still(Image image, const std::string& path) {
  if (std::string e = WritePng(image, path); !e.empty()) return e;
  const int held = int(std::lround(render_.still_seconds * render_.video_fps));
  if (held > 0) Submit(std::move(image), held);
  return error_;
}

std::string FrameRecorder::RecordStill(const Frame& frame, const std::string& path) {
  if (!ok()) return error_;
  Image image;
  if (std::string e = renderer_->Render(frame, &image); !e.empty()) return e;
  return Still(std::move(image), path);
}

std::string FrameRecorder::RecordStill(const Canvas& canvas, const std::string& path) {
  if (!ok()) return error_;
  Image image;
  if (std::string e = renderer_->Render(canvas, &image); !e.empty()) return e;
  return Still(std::move(image), path);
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
