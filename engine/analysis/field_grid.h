// A regular grid of square cells over the container, on which coarse-grained fields
// live and are stored (run.h5 /fields). Plain data, no dependencies.
#pragma once

#include <cmath>
#include <cstddef>

namespace furrow {

struct FieldGrid {
  double x0 = 0.0, y0 = 0.0;  // m, lower-left corner of cell (0, 0)
  double cell = 0.0;          // m, side of the (square) cells
  int nx = 0, ny = 0;

  double CellX(int i) const { return x0 + (i + 0.5) * cell; }
  double CellY(int j) const { return y0 + (j + 0.5) * cell; }
  size_t Index(int i, int j) const { return static_cast<size_t>(j) * nx + i; }
  size_t size() const { return static_cast<size_t>(nx) * static_cast<size_t>(ny); }
  // The cell containing (x, y); false when the point is outside the grid.
  bool Locate(double x, double y, int* i, int* j) const {
    if (!(cell > 0.0)) return false;
    const double fi = std::floor((x - x0) / cell), fj = std::floor((y - y0) / cell);
    if (!(fi >= 0.0 && fi < nx && fj >= 0.0 && fj < ny)) return false;
    *i = static_cast<int>(fi);
    *j = static_cast<int>(fj);
    return true;
  }
};

}  // namespace furrow
