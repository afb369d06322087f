// What a picture draws around its plot: the border, the title and header line, the notes
// band, the colour bars and the legend row under the plot (scale bar, arrow, lines).
#pragma once

#include <string>
#include <vector>

#include "render/frame.h"
#include "render/layout.h"
#include "render/painter.h"
#include "render/render_stats.h"

namespace furrow {

// Shared by the decorations and the chart.
inline constexpr Rgba kInk = {0.1f, 0.1f, 0.12f, 1.0f};

void DrawPlotBorder(Painter& p, const Layout& L);

// The title and the header texts where L put them, and the texts placed in pixels.
void DrawHeader(Painter& p, const std::string& title, const std::vector<TextItem>& texts,
                const Layout& L, RenderStats* stats);

// The notes band and its lines, when L has one.
void DrawNotes(Painter& p, const Layout& L);

void DrawColorBars(Painter& p, const std::vector<ColorBarLayout>& bars, const Layout& L);

// The legend row: scale bar, arrow legend, labelled lines and polygons, the contour.
void DrawFooter(Painter& p, const Frame& f, const Layout& L);

}  // namespace furrow
