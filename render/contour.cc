#include "render/contour.h"

#include <cmath>

namespace furrow {

void ContourSegments(const ScalarGrid& g, double level, bool log_space,
                     std::vector<std::array<double, 4>>* out) {
  auto value = [&](int i, int j) {
    double v = g.values[static_cast<size_t>(j) * g.nx + i];
    if (log_space) v = v > 0.0 ? std::log10(v) : NAN;
    return v;
  };
  if (log_space) level = level > 0.0 ? std::log10(level) : NAN;
  if (!std::isfinite(level)) return;
  auto cx = [&](double i) { return g.x0 + (i + 0.5) * g.cell_w; };
  auto cy = [&](double j) { return g.y0 + (j + 0.5) * g.cell_h; };
  for (int j = 0; j + 1 < g.ny; ++j) {
    for (int i = 0; i + 1 < g.nx; ++i) {
      // Corners counter-clockwise from the lower left.
      const double v[4] = {value(i, j), value(i + 1, j), value(i + 1, j + 1), value(i, j + 1)};
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
          !std::isfinite(v[3])) {
        continue;
      }
      int code = 0;
      for (int k = 0; k < 4; ++k) code |= (v[k] > level ? 1 : 0) << k;
      if (code == 0 || code == 15) continue;
      const double px[4] = {cx(i), cx(i + 1), cx(i + 1), cx(i)};
      const double py[4] = {cy(j), cy(j), cy(j + 1), cy(j + 1)};
      // Crossing on edge k (between corner k and k+1).
      auto cross = [&](int k, double* x, double* y) {
        const int a = k, b = (k + 1) % 4;
        const double t = (level - v[a]) / (v[b] - v[a]);
        *x = px[a] + t * (px[b] - px[a]);
        *y = py[a] + t * (py[b] - py[a]);
      };
      std::vector<int> edges;
      for (int k = 0; k < 4; ++k) {
        const bool a = (code >> k) & 1, b = (code >> ((k + 1) % 4)) & 1;
        if (a != b) edges.push_back(k);
      }
      if (edges.size() == 2) {
        double x0, y0, x1, y1;
        cross(edges[0], &x0, &y0);
        cross(edges[1], &x1, &y1);
        out->push_back({x0, y0, x1, y1});
      } else if (edges.size() == 4) {
        // Saddle: the centre's value decides which corners connect.
        const bool centre_above = (v[0] + v[1] + v[2] + v[3]) * 0.25 > level;
        const bool corner0_above = code & 1;
        double x[4], y[4];
        for (int k = 0; k < 4; ++k) cross(k, &x[k], &y[k]);
        if (centre_above == corner0_above) {
          out->push_back({x[0], y[0], x[1], y[1]});
          out->push_back({x[2], y[2], x[3], y[3]});
        } else {
          out->push_back({x[3], y[3], x[0], y[0]});
          out->push_back({x[1], y[1], x[2], y[2]});
        }
      }
    }
  }
}

}  // namespace furrow
