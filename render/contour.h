// The iso-line of a cell-centred scalar grid at one level, by marching squares.
#pragma once

#include <array>
#include <vector>

#include "render/frame.h"

namespace furrow {

// Segments {x0, y0, x1, y1} in world metres where `g` crosses `level`; on a log scale
// (`log_space`) the crossing is found in log10 of the values. Cells with a NaN corner
// have none; saddles are resolved by the cell's mean value.
void ContourSegments(const ScalarGrid& g, double level, bool log_space,
                     std::vector<std::array<double, 4>>* out);

}  // namespace furrow
