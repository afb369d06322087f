// What makes a Frame or a Canvas impossible to draw (the renderer refuses it whole, with
// this message), as opposed to single items it skips (render_stats.h).
#pragma once

#include <string>

#include "render/canvas.h"
#include "render/frame.h"

namespace furrow {

// "" or what is wrong: the world rectangle, a misshapen grid, unequal chart series,
// non-finite settings.
std::string ValidateFrame(const Frame& frame);

// "" or what is wrong with the grid, a panel (named by its number) or the shared chart.
std::string ValidateCanvas(const Canvas& canvas);

}  // namespace furrow
