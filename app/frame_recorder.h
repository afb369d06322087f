// Frames while a run simulates (or from a finished run's snapshots): decides when a
// frame is due, renders it (one run's Frame, or a Canvas of several runs side by side)
// and hands it to the frame sink (frames/00001.png ... and video.mp4, written on a
// background thread).
#pragma once

#include <memory>
#include <string>

#include "app/frame_builder.h"
#include "app/frame_schedule.h"
#include "app/render_model.h"
#include "render/canvas.h"
#include "render/frame_sink.h"
#include "render/renderer.h"

namespace furrow {

class FrameRecorder {
 public:
  // Opens the renderer and the sink for `render` in out_dir; frames fall due on
  // `schedule`. On failure error() says why (the run goes on without frames and says so).
  FrameRecorder(const RenderModel& render, const std::string& out_dir,
                const FrameSchedule& schedule);
  ~FrameRecorder();

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& notice() const { return sink_.notice(); }

  // True when a frame is due at this plate displacement / simulated time (s >= 0).
  bool Due(double plate_displacement, double time);

  // Renders one frame into the sequence.
  void Record(const Frame& frame);
  void Record(const Canvas& canvas);
  // Renders the closing still: written to `path` as well, and held in the video for
  // render.still_seconds. "" or an error.
  std::string RecordStill(const Frame& frame, const std::string& path);
  std::string RecordStill(const Canvas& canvas, const std::string& path);
  // Renders one frame to a PNG file of its own (figures). "" or an error.
  std::string RenderPng(const Frame& frame, const std::string& path);

  // Finishes the video. Returns a line for the user (where the frames went, or why not);
  // a frame or the video that could not be written leaves ok() false.
  std::string Close();

 private:
  void Submit(Image image, int video_frames);
  std::string Still(Image image, const std::string& path);

  RenderModel render_;
  FrameSchedule schedule_;
  std::string out_dir_, error_;
  std::unique_ptr<Renderer> renderer_;
  FrameSink sink_;
  double next_due_ = 0.0;
  int frames_ = 0;
  bool closed_ = false;
};

}  // namespace furrow
