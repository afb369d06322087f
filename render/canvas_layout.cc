#include "render/canvas_layout.h"

#include <algorithm>
#include <cmath>

namespace furrow {

namespace {

bool SameScale(const ColorScale& a, const ColorScale& b) {
  return a.map == b.map && a.min == b.min && a.max == b.max && a.log == b.log &&
         a.label == b.label && a.unit == b.unit;
}

// The scale every panel that has one shows, when they all show the same and there are
// at least two of them; nothing otherwise.
std::optional<ColorScale> SharedScale(const Canvas& canvas,
                                      std::optional<ColorScale> (*resolve)(const Frame&)) {
  if (!canvas.share_color_bars) return std::nullopt;
  std::optional<ColorScale> shared;
  int count = 0;
  for (const Frame& f : canvas.panels) {
    const std::optional<ColorScale> s = resolve(f);
    if (!s) continue;
    if (shared && !SameScale(*shared, *s)) return std::nullopt;
    shared = s;
    ++count;
  }
  if (count < 2) return std::nullopt;
  return shared;
}

}  // namespace

CanvasLayout ComputeCanvasLayout(const Canvas& canvas, int width, int height, Font& font) {
  CanvasLayout C;
  const LayoutMetrics m = MetricsFor(width, height);
  Layout& H = C.header;
  H.width = width;
  H.height = height;
  H.area = {0.0, 0.0, double(width), double(height)};
  H.base = m.base;
  H.scale_factor = m.scale_factor;
  H.body_px = m.body_px;
  H.title_px = m.title_px;
  H.small_px = m.small_px;
  H.margin = m.margin;
  H.header_x = m.margin;
  const double gap = m.margin;
  const double header_bottom =
      std::round(LayoutHeader(canvas.title, canvas.texts, canvas.notes, canvas.note_lines, m.margin,
                              m.margin, width - 2 * m.margin, font, &H));

  // A figure of charts: they tile what the header leaves, a small gap between them.
  if (!canvas.charts.empty()) {
    const int cols = std::max(1, canvas.columns), rows = std::max(1, canvas.rows);
    const double cell_w = std::floor((width - 2 * m.margin) / cols);
    const double cell_h = std::floor(std::max(1.0, height - m.margin - header_bottom) / rows);
    const double inner = std::round(0.25 * gap);
    for (size_t i = 0; i < canvas.charts.size(); ++i) {
      const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
      C.chart_cells.push_back(PixelRect{m.margin + col * cell_w + inner,
                                        header_bottom + row * cell_h + inner, cell_w - 2 * inner,
                                        cell_h - 2 * inner});
    }
    return C;
  }

  // The shared colour bars, in a column right of the panels.
  const std::optional<ColorScale> circles = SharedScale(canvas, &ResolvedCircleScale);
  const std::optional<ColorScale> grid = SharedScale(canvas, &ResolvedGridScale);
  C.shared_circle_bar = circles.has_value();
  C.shared_grid_bar = grid.has_value();
  if (circles) C.bars.push_back(MakeColorBar(*circles, H));
  if (grid) C.bars.push_back(MakeColorBar(*grid, H));
  std::vector<double> block_w;
  double right_w = 0.0;
  for (const ColorBarLayout& b : C.bars) {
    block_w.push_back(ColorBarBlockWidth(b, H, font));
    right_w += block_w.back();
  }

  // The chart across the bottom, about a third of the picture; the cells tile the rest,
  // each panel keeping its own margin inside its cell. Captions are a little smaller than
  // the canvas's title.
  const int cols = std::max(1, canvas.columns), rows = std::max(1, canvas.rows);
  LayoutMetrics panel = m;
  panel.title_px = m.body_px;
  // The panels' captions a little below the header (their cells start with a margin).
  const double top = header_bottom - 0.4 * m.margin;
  const double grid_w = width - right_w - (C.bars.empty() ? 0.0 : m.margin);
  const double cell_w = std::floor(grid_w / cols);
  double chart_h = canvas.chart ? std::round(std::clamp(0.32 * height, 120.0, 0.45 * height)) : 0.0;
  auto lay_out = [&](double y, double cell_h) {
    C.cells.clear();
    C.panels.clear();
    for (size_t i = 0; i < canvas.panels.size(); ++i) {
      const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
      const PixelRect cell = {col * cell_w, std::round(y + row * cell_h), cell_w, cell_h};
      C.cells.push_back(cell);
      const FrameArea where{cell, !C.shared_circle_bar, !C.shared_grid_bar};
      C.panels.push_back(LayoutFrame(canvas.panels[i], width, height, panel, where, font));
    }
  };
  const double bottom = height - m.margin - (canvas.chart ? chart_h + 0.5 * gap : 0.0);
  double cell_h = std::floor(std::max(1.0, bottom - top) / rows);
  lay_out(top, cell_h);
  // Panels whose plots are held by their width leave room below them: the chart takes it
  // (up to half the picture), the rest centres the whole.
  double need = 0.0;
  for (const Layout& L : C.panels) need = std::max(need, std::ceil(L.content_height));
  const double spare = (bottom - top) - rows * need;
  double y = top;
  if (spare > 1.0) {
    const double grow = canvas.chart ? std::min(spare, 0.5 * height - chart_h) : 0.0;
    chart_h += std::max(0.0, grow);
    y += std::round(0.5 * (spare - std::max(0.0, grow)));
    cell_h = need;
    lay_out(y, cell_h);
  }
  if (canvas.chart) {
    C.chart = PixelRect{m.margin, std::round(y + rows * cell_h + 0.5 * gap), width - 2 * m.margin,
                        chart_h};
  }

  // The bars span the panels' plots from the top of the first to the bottom of the last.
  if (!C.bars.empty() && !C.panels.empty()) {
    double right = 0.0, top = INFINITY, low = -INFINITY;
    for (const Layout& L : C.panels) {
      right = std::max(right, L.plot.Right());
      top = std::min(top, L.plot.y);
      low = std::max(low, L.plot.Bottom());
    }
    double bx = right;
    for (size_t i = 0; i < C.bars.size(); ++i) {
      PlaceColorBar(bx, block_w[i], top, low - top, H, &C.bars[i]);
      bx += block_w[i];
    }
  }
  return C;
}

}  // namespace furrow
