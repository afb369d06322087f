// Where the parts of a Canvas go (pixels): its header, each panel's frame layout in its
// cell, the shared colour bars and the shared chart. Pure geometry, like layout.h.
#pragma once

#include <optional>
#include <vector>

#include "render/canvas.h"
#include "render/font.h"
#include "render/layout.h"

namespace furrow {

struct CanvasLayout {
  Layout header;                     // the canvas's title, texts and notes (no plot)
  std::vector<PixelRect> cells;      // one per panel
  std::vector<Layout> panels;        // each panel's frame laid out in its cell
  std::vector<ColorBarLayout> bars;  // the shared bars (circles' first)
  bool shared_circle_bar = false, shared_grid_bar = false;
  std::optional<PixelRect> chart;
  std::vector<PixelRect> chart_cells;  // a canvas of charts: where each chart goes
};

// The canvas must have columns, rows >= 1, at most columns * rows panels, and panels
// with valid world rectangles.
CanvasLayout ComputeCanvasLayout(const Canvas& canvas, int width, int height, Font& font);

}  // namespace furrow
