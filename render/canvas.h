// Several pictures side by side in one: e.g. three runs at the same plate travel. Each
// panel is a whole Frame (its world content, its title and header texts as its caption,
// its legend row) drawn in its cell of a columns x rows grid; the canvas adds what the
// panels share: a title, header texts and notes above them, one colour bar for each
// quantity that every panel shows on the same scale, and one chart under them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/frame.h"

namespace furrow {

struct Canvas {
  int columns = 1, rows = 1;  // the grid; panels fill it row by row
  std::vector<Frame> panels;  // at most columns * rows; each Frame's background is ignored
  // A figure of charts alone (no world): with no panels, these fill the grid's cells row by
  // row, each with its own axes, title and legend. A canvas holds panels or charts.
  std::vector<Chart> charts;

  std::string title;
  std::vector<TextItem> texts;  // header texts under the title (kHeader and kPixel)
  std::vector<std::string> notes;
  int note_lines = 0;  // as Frame::note_lines

  // A colour bar is drawn once, right of the panels, when every panel that has one shows
  // the same quantity on the same scale (map, range, log, label, unit); else each panel
  // keeps its own. false: every panel keeps its own.
  bool share_color_bars = true;
  std::optional<Chart> chart;  // under the panels, across the picture (placement ignored)
  Rgba background = {1.0f, 1.0f, 1.0f, 1.0f};
};

}  // namespace furrow
