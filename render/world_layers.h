// The layers drawn in the world, clipped to the plot: the scalar grid (under or over the
// grains), the grains, polygons, walls and plate, the grid's contour, polylines, arrows
// and texts placed in world metres.
#pragma once

#include "render/frame.h"
#include "render/layout.h"
#include "render/painter.h"
#include "render/render_stats.h"

namespace furrow {

// Draws every world layer of `f` into L.plot, bottom to top; items that cannot be drawn
// are skipped and counted in *stats.
void DrawWorldLayers(Painter& p, const Frame& f, const Layout& L, RenderStats* stats);

}  // namespace furrow
