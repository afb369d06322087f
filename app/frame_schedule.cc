#include "app/frame_schedule.h"

#include <algorithm>
#include <cmath>

namespace furrow {

FrameSchedule::FrameSchedule(const RenderModel& render, double plate_speed)
    : frames_per_second_(render.frames_per_second), spans_(render.playback) {
  if (render.frames_per_mm > 0.0) {
    base_per_mm_ = render.frames_per_mm;
  } else if (spans_.empty()) {
    // As before spans existed: the clock on simulated time (the same frames for a run
    // at constant speed, but no rounding through the speed).
    per_second_ = true;
  } else {
    base_per_mm_ = plate_speed > 0.0 ? render.frames_per_second / (1e3 * plate_speed) : 0.0;
  }
}

double FrameSchedule::FramesPerMm(double x) const {
  for (const PlaybackSpan& s : spans_) {
    if (x >= s.from && x < s.to) return s.frames_per_mm;
  }
  return base_per_mm_;
}

double FrameSchedule::Clock(double x, double t) const {
  if (per_second_) return t * frames_per_second_;
  // The base rate over the whole travel, corrected over each span by its own rate.
  double clock = 1e3 * x * base_per_mm_;
  for (const PlaybackSpan& s : spans_) {
    const double overlap = std::max(0.0, std::min(x, s.to) - std::max(0.0, s.from));
    if (x > s.from) clock += 1e3 * overlap * (s.frames_per_mm - base_per_mm_);
  }
  return clock;
}

std::vector<double> FrameSchedule::Travels(double travel) const {
  std::vector<double> out;
  if (per_second_ || !(travel >= 0.0)) return out;
  // The clock is piecewise linear in x: walk its pieces, and in each put the frames where
  // it passes a whole number.
  std::vector<double> edges = {0.0, travel};
  for (const PlaybackSpan& s : spans_) {
    for (double e : {s.from, s.to}) {
      if (e > 0.0 && e < travel) edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  int next = 0;  // the next frame's number
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i], b = edges[i + 1];
    const double rate = 1e3 * FramesPerMm(0.5 * (a + b));  // frames per m
    const double c0 = Clock(a, 0.0), c1 = Clock(b, 0.0);
    for (; next <= c1 + 1e-9; ++next) {
      out.push_back(rate > 0.0 ? std::clamp(a + (next - c0) / rate, a, b) : a);
    }
  }
  return out;
}

}  // namespace furrow
