// When a run's frames are due: per mm of plate travel (render.frames_per_mm), else per
// second of simulated time (render.frames_per_second), and over the lesson's playback
// spans at their own rate per mm (slow motion of the first centimetre, say).
//
// One clock for both uses: frame k is due where the clock reaches k. A live run asks
// Clock() at each step; a replay asks Travels() for the travel of every frame.
#pragma once

#include <vector>

#include "app/render_model.h"

namespace furrow {

class FrameSchedule {
 public:
  // plate_speed (m/s) turns frames per second into frames per mm where spans need it.
  FrameSchedule(const RenderModel& render, double plate_speed);

  // The clock at plate displacement x (m) and simulated time t (s >= 0).
  double Clock(double x, double t) const;

  // The travel (m) of frames 0, 1, 2, ... for travel from 0 to `travel`: where the clock
  // reaches each whole number. Empty when the clock runs on time alone (no spans and no
  // frames_per_mm): a replay then takes one frame per snapshot.
  std::vector<double> Travels(double travel) const;

  // Frames per mm of travel at x (the span's rate, or the base rate).
  double FramesPerMm(double x) const;

 private:
  double base_per_mm_ = 0.0;  // frames per mm outside the spans
  bool per_second_ = false;   // no spans and no frames_per_mm: the clock runs on time
  double frames_per_second_ = 0.0;
  std::vector<PlaybackSpan> spans_;
};

}  // namespace furrow
