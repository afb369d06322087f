// The renderer's whole input: a plain description of one picture, in world metres.
// The app fills it from engine state; nothing here knows what a grain or a plate is.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"

namespace furrow {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct Point {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

// The part of the world the plot shows, in metres, y up.
struct WorldRect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double Width() const { return x1 - x0; }
  double Height() const { return y1 - y0; }
};

// A disk. Coloured through Frame::circle_scale when `value` is finite, else `color`.
struct Circle {
  double x = 0.0, y = 0.0;  // m, centre
  double r = 0.0;           // m, > 0
  double value = kNoValue;  // the quantity it is coloured by (units of circle_scale)
  Rgba color = {0.62f, 0.60f, 0.56f, 1.0f};
};

// A wall or the plate: a straight band of the given thickness, with square ends.
struct Segment {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  // m
  double thickness = 0.002;                       // m (drawn at least 1.5 px wide)
  Rgba color = {0.15f, 0.15f, 0.18f, 1.0f};
};

// A vector (e.g. a grain's displacement) drawn from its origin, scaled by ArrowLayer::scale.
struct Arrow {
  double x = 0.0, y = 0.0;    // m, origin
  double dx = 0.0, dy = 0.0;  // m (or any unit: the layer's scale turns it into metres drawn)
};

struct ArrowLayer {
  std::vector<Arrow> items;
  double scale = 1.0;          // metres drawn per unit of the vector (2 = twice the true length)
  double legend_length = 0.0;  // length of the legend arrow in vector units; 0 = no legend
  std::string legend_unit = "mm";   // legend prints legend_length in this: "mm", "m", "mm/s", ...
  double legend_unit_factor = 1e3;  // vector units -> legend_unit (1e3: m -> mm)
  std::string legend_label = "displacement";
  Rgba color = {0.05f, 0.05f, 0.05f, 0.9f};
};

// Values on a regular grid of cells, drawn as flat-coloured cells; NaN cells are transparent.
struct ScalarGrid {
  double x0 = 0.0, y0 = 0.0;          // m, lower-left corner of cell (0, 0)
  double cell_w = 0.0, cell_h = 0.0;  // m, > 0
  int nx = 0, ny = 0;
  std::vector<double> values;  // nx * ny, row-major from the bottom row: values[j * nx + i]
  ColorScale scale;            // min >= max: the range of the finite values (positive ones if log)
  double opacity = 1.0;
  // false: flat cells (honest about the grid's resolution); true: colours interpolated
  // bilinearly between cell centres (smoother figures; masked cells fade out at the edges).
  bool smooth = false;
  std::optional<double> contour_level;  // draws the iso-line at this value (e.g. I = 1e-3)
  Rgba contour_color = {1.0f, 1.0f, 1.0f, 1.0f};
  std::string contour_label;  // legend entry for the contour, e.g. "I = 10⁻³"
};

// A polyline in the world: shear band, pile surface, ...
struct Polyline {
  std::vector<Point> points;  // m
  Rgba color = {0.85f, 0.1f, 0.1f, 1.0f};
  double width_px = 2.0;  // at 1920x1080; scaled with the image
  bool dashed = false;
  std::string label;  // non-empty: listed in the legend below the plot
};

// A filled, convex polygon in the world (e.g. the wedge model's triangle over the grains),
// drawn translucent over the grains with an outline.
struct Polygon {
  std::vector<Point> points;  // m, in order around the outline; convex (drawn as a fan)
  Rgba fill = {0.10f, 0.30f, 0.85f, 0.25f};
  Rgba outline = {0.10f, 0.30f, 0.85f, 1.0f};
  double outline_px = 2.0;  // at 1920x1080; 0 = none
  bool dashed = false;      // the outline
  std::string label;        // non-empty: listed in the legend below the plot
};

enum class TextPlacement {
  kHeader,  // in the line under the title, left to right in order ("t = 0.512 s", ...)
  kWorld,   // left end of the baseline at (x, y) in metres, with a light halo
  kPixel,   // left end of the baseline at (x, y) in pixels from the top-left corner
};

struct TextItem {
  std::string text;  // UTF-8 (Greek, µ, superscripts: whatever DejaVu Sans has)
  TextPlacement placement = TextPlacement::kHeader;
  double x = 0.0, y = 0.0;
  Rgba color = {0.0f, 0.0f, 0.0f, 1.0f};
  double size = 1.0;  // relative to the body text size
};

struct ChartSeries {
  std::string label;  // "drag"; "" = not in the legend
  std::vector<double> x, y;
  Rgba color = {0.0f, 0.0f, 0.0f, 0.0f};  // alpha 0: the next palette colour
  bool dashed = false;
  // A band around the series (e.g. mean +- one standard error): the area between band_lo
  // and band_hi filled in the series' colour, translucent, under every line. Empty: none;
  // else one value each per x (a NaN leaves a gap).
  std::vector<double> band_lo = {}, band_hi = {};
  // A scatter: each point a dot, no line between them; x_err and y_err (empty, or one
  // half-length per point) draw error bars.
  bool markers = false;
  std::vector<double> x_err = {}, y_err = {};
};

enum class ChartPlacement {
  kAuto,  // below the plot when there is room (4:3), else the top-right inset
  kInsetTopRight,
  kInsetTopLeft,
  kBelow,
};

// An x-y chart with real axes: e.g. drag and lift (N/m) against plate displacement (mm).
struct Chart {
  std::string title;  // "" = none; else a line above the legend row (a figure's panel)
  std::vector<ChartSeries> series;
  std::string x_label, x_unit;  // "plate displacement x", "mm"
  std::string y_label, y_unit;  // "force", "N/m"
  ChartPlacement placement = ChartPlacement::kAuto;
  double inset_width = 0.36;   // fraction of the plot's width, for inset placements
  double inset_height = 0.32;  // fraction of the plot's height
  // Fixed axis ranges (NaN = from the data): a video's chart that does not rescale as its
  // series grow. y still always includes 0.
  double x_min = kNoValue, x_max = kNoValue;
  double y_min = kNoValue, y_max = kNoValue;
  bool x_log = false;  // a log10 x axis (decade ticks); points with x <= 0 are left out
};

struct Frame {
  WorldRect world;    // must have positive width and height
  std::string title;  // top line
  std::vector<TextItem> texts;
  // Short notes for the viewer (a lesson's captions): centred lines on a pale band under
  // the header, wrapped to the picture. note_lines reserves that many lines whether notes
  // are given or not, so that a video's layout holds still while notes come and go.
  std::vector<std::string> notes;
  int note_lines = 0;

  std::vector<Circle> circles;
  ColorScale circle_scale;    // used by circles with a finite value; shown as a colour bar
  double circle_alpha = 1.0;  // < 1 lets a grid underneath show through
  bool circle_outline = true;

  std::vector<Segment> segments;
  ArrowLayer arrows;
  std::optional<ScalarGrid> grid;
  bool grid_over_circles = false;  // default: grid under the grains
  std::vector<Polygon> polygons;   // over the grains and the grid, under the walls
  std::vector<Polyline> polylines;
  std::optional<Chart> chart;

  bool scale_bar = true;  // a length bar under the plot (e.g. "50 mm")
  Rgba background = {1.0f, 1.0f, 1.0f, 1.0f};
  Rgba plot_background = {0.97f, 0.97f, 0.96f, 1.0f};
};

}  // namespace furrow
