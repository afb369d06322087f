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
  PixelRect bar;     // the gradient; t = 0 at the bottom edge, t = 1 at the top edge
  ColorScale scale;  // with its range resolved (never min >= max)
  std::vector<Tick> ticks;
  std::string title;  // "label (unit)", drawn rotated to the right of the tick labels
  double tick_length = 0.0;
  double label_x = 0.0;  // left edge of the tick labels
  double title_x = 0.0;  // centre line of the rotated title
};

// The sizes that follow the picture's area: text, margins, line widths.
struct LayoutMetrics {
  double base = 120.0;  // one length unit: 120 px at 1920x1080, growing with sqrt(area)
  int body_px = 0, title_px = 0, small_px = 0;  // font sizes
  double margin = 0.0;
  double scale_factor = 1.0;  // 1 at 1920x1080: widths given "at 1080p" are multiplied by it
};

// The metrics of a width x height picture.
LayoutMetrics MetricsFor(int width, int height);

struct Layout {
  int width = 0, height = 0;  // the whole picture
  PixelRect area;             // the part laid out: the whole picture, or a canvas's panel
  double base = 0.0;          // LayoutMetrics::base
  int body_px = 0, title_px = 0, small_px = 0;  // font sizes
  double margin = 0.0;
  double scale_factor = 1.0;  // 1 at 1920x1080: widths given "at 1080p" are multiplied by it

  WorldRect world;
  PixelRect plot;  // the world rectangle, aspect kept
  double px_per_m = 0.0;

  double header_x = 0.0;  // left end of the title and header lines
  double title_baseline = 0.0;
  std::vector<double> header_baselines;        // one per header line
  std::vector<std::vector<int>> header_lines;  // indices into Frame::texts, per line
  std::optional<PixelRect> notes_band;         // the pale band behind the notes
  std::vector<std::string> note_lines;         // Frame::notes wrapped to the band
  std::vector<double> note_baselines;          // one per reserved line
  double footer_baseline = 0.0;                // legend row under the plot
  double content_height = 0.0;  // px the frame needs in its area at this plot size
  // The circles' and the grid's scales with their ranges resolved (when the frame has
  // scaled circles / a grid), and the bars drawn for them (circles' first), which a panel
  // leaves to its canvas when the canvas shares them.
  std::optional<ColorScale> circle_scale, grid_scale;
  std::vector<ColorBarLayout> bars;
  int circle_bar = -1, grid_bar = -1;  // index into bars, or -1
  std::optional<PixelRect> chart;

  double ToPixelX(double x) const { return plot.x + (x - world.x0) * px_per_m; }
  double ToPixelY(double y) const { return plot.y + plot.h - (y - world.y0) * px_per_m; }
};

// The range of a scale: its own when min < max, else that of the finite values (positive ones
// on a log scale); a degenerate range is widened so that it has a width.
ColorScale ResolveScale(const ColorScale& scale, const std::vector<double>& values);

// A frame's circle scale (when it has circles with values) and grid scale (when it has a
// grid), resolved as its colour bars show them.
std::optional<ColorScale> ResolvedCircleScale(const Frame& frame);
std::optional<ColorScale> ResolvedGridScale(const Frame& frame);

// "label (unit)", or the label alone.
std::string AxisTitle(const std::string& label, const std::string& unit);

// Lays out `frame` on a width x height picture. The frame must have a valid world rect.
Layout ComputeLayout(const Frame& frame, int width, int height, Font& font);

// Where a frame goes in a bigger picture (a panel of a Canvas), and which of its colour
// bars it draws itself (false: one bar drawn for several panels).
struct FrameArea {
  PixelRect area;
  bool circle_bar = true;
  bool grid_bar = true;
};

// Lays out `frame` in `where.area` of a width x height picture with the metrics given.
Layout LayoutFrame(const Frame& frame, int width, int height, const LayoutMetrics& metrics,
                   const FrameArea& where, Font& font);

// The title, the header texts and the notes from `top` down, starting at x, wrapped to
// max_w; fills the header fields of *L (L's metrics must be set). Returns the y below.
double LayoutHeader(const std::string& title, const std::vector<TextItem>& texts,
                    const std::vector<std::string>& notes, int note_lines, double x, double top,
                    double max_w, Font& font, Layout* L);

// A colour bar of a resolved scale, and the width of its block (gap, bar, ticks, labels,
// title) on the right of a plot.
ColorBarLayout MakeColorBar(const ColorScale& resolved, const Layout& L);
double ColorBarBlockWidth(const ColorBarLayout& bar, const Layout& L, Font& font);
// Places a bar's gradient at (x, y) w x h and its ticks, labels and title beside it; the
// block starts at block_x and is block_w wide.
void PlaceColorBar(double block_x, double block_w, double y, double h, const Layout& L,
                   ColorBarLayout* bar);

// Splits `text` at spaces into lines no wider than max_w px at `px` (a word longer than
// the line stands alone).
std::vector<std::string> WrapText(const std::string& text, double max_w, int px, Font& font);

}  // namespace furrow
