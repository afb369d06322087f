// Where each part of a picture goes, in pixels (origin top-left, y down). Pure geometry: the
// renderer draws what this decides, and tests use it to know where to look.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/font.h"
#include "render/frame.h"
#include "render/ticks.h"

namespace furrow {

struct PixelRect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double Right() const { return x + w; }
  double Bottom() const { return y + h; }
};

struct ColorBarLayout {
  PixelRect bar;       // the gradient; t = 0 at the bottom edge, t = 1 at the top edge
  ColorScale scale;    // with its range resolved (never min >= max)
  std::vector<Tick> ticks;
  std::string title;   // "label (unit)", drawn rotated to the right of the tick labels
  double tick_length = 0.0;
  double label_x = 0.0;  // left edge of the tick labels
  double title_x = 0.0;  // centre line of the rotated title
};

struct Layout {
  int width = 0, height = 0;
  int body_px = 0, title_px = 0, small_px = 0;  // font sizes
  double margin = 0.0;
  double scale_factor = 1.0;  // 1 at 1920x1080: widths given "at 1080p" are multiplied by it

  WorldRect world;
  PixelRect plot;        // the world rectangle, aspect kept
  double px_per_m = 0.0;

  double title_baseline = 0.0;
  std::vector<double> header_baselines;          // one per header line
  std::vector<std::vector<int>> header_lines;    // indices into Frame::texts, per line
  double footer_baseline = 0.0;                  // legend row under the plot
  std::vector<ColorBarLayout> bars;              // circles' scale first, then the grid's
  int circle_bar = -1, grid_bar = -1;            // index into bars, or -1
  std::optional<PixelRect> chart;

  double ToPixelX(double x) const { return plot.x + (x - world.x0) * px_per_m; }
  double ToPixelY(double y) const { return plot.y + plot.h - (y - world.y0) * px_per_m; }
};

// The range of a scale: its own when min < max, else that of the finite values (positive ones
// on a log scale); a degenerate range is widened so that it has a width.
ColorScale ResolveScale(const ColorScale& scale, const std::vector<double>& values);

// "label (unit)", or the label alone.
std::string AxisTitle(const std::string& label, const std::string& unit);

// Lays out `frame` on a width x height picture. The frame must have a valid world rect.
Layout ComputeLayout(const Frame& frame, int width, int height, Font& font);

}  // namespace furrow
