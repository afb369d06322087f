// An x-y chart with real axes in a panel of the picture: a white panel, grid lines,
// ticks and their labels, axis titles, the series clipped to the axes, and a legend row.
#pragma once

#include "render/frame.h"
#include "render/layout.h"
#include "render/painter.h"

namespace furrow {

// Draws `chart` in `panel` (pixels), with L's text sizes and line widths.
void DrawChart(Painter& p, const Chart& chart, const PixelRect& panel, const Layout& L);

}  // namespace furrow
