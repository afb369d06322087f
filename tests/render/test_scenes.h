// Synthetic frames for the render tests: a plausible bed of disks with walls and a tilted
// plate, and the fields and overlays the app will draw on it. Deterministic (own RNG).
#pragma once

#include <string>

#include "render/canvas.h"
#include "render/frame.h"

namespace furrow::test {

// The container (0.6 m x 0.3 m), walls, a 60 degree plate with its lower edge 0.08 m under
// the 0.2 m surface, ~1100 grains (radii 4..6 mm) with a pile ahead of the plate.
Frame BedFrame();

// Adds title and the header line (t, x, drag, lift).
void AddHeader(Frame* f);
// Grain values: speed (m/s), decaying away from the plate.
void ColorBySpeed(Frame* f, Colormap map);
// Displacement arrows (m) on every grain, a legend arrow of 10 mm, drawn x2.
void AddDisplacementArrows(Frame* f);
// Inertial number on a 120 x 60 grid, log scale, masked above the surface, contour at 1e-3.
void AddInertialNumberGrid(Frame* f);
// Signed vertical velocity (m/s) on a grid, diverging map centred on 0.
void AddVerticalVelocityGrid(Frame* f);
// Shear band (dashed) and pile surface.
void AddOverlayLines(Frame* f);
// Drag and lift (N/m) against displacement (mm).
void AddForceChart(Frame* f, ChartPlacement placement);

// The wedge model's triangle over the pile ahead of the plate, labelled.
void AddWedgePolygon(Frame* f);

// Three panels side by side (3 x 1): the bed coloured by speed on one scale (one shared
// colour bar), the second with arrows, the third with the wedge and the overlay lines;
// a title, a header text, a note, and one chart of three runs' drag (solid) and lift
// (dashed) on fixed axes.
Canvas GoldenCanvas();

// One of the golden scenes by name: "flat_grains", "viridis_speed", "arrows_magma",
// "grid_log_magma", "diverging_grid", "chart_16x9", "layout_4x3".
Frame GoldenScene(const std::string& name);

}  // namespace furrow::test
