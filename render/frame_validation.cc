#include "render/frame_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace furrow {

namespace {

bool Finite(double a) { return std::isfinite(a); }

// Every series' arrays agree in length (the optional ones empty or as long as x).
std::string ValidateChart(const Chart& c, const std::string& what) {
  for (const ChartSeries& s : c.series) {
    const std::string name = what + ": series '" + s.label + "'";
    if (s.x.size() != s.y.size()) {
      return name + " has " + std::to_string(s.x.size()) + " x values and " +
             std::to_string(s.y.size()) + " y values";
    }
    const std::pair<const char*, const std::vector<double>*> optional[] = {
        {"band_lo", &s.band_lo}, {"band_hi", &s.band_hi}, {"x_err", &s.x_err}, {"y_err", &s.y_err}};
    for (const auto& [key, values] : optional) {
      if (!values->empty() && values->size() != s.x.size()) {
        return name + " has " + std::to_string(values->size()) + " " + key + " values for " +
               std::to_string(s.x.size()) + " points (give one per point, or none)";
      }
    }
    if (s.band_lo.empty() != s.band_hi.empty()) {
      return name + ": a band needs both band_lo and band_hi";
    }
  }
  return "";
}

}  // namespace

std::string ValidateFrame(const Frame& f) {
  const WorldRect& w = f.world;
  if (!Finite(w.x0) || !Finite(w.y0) || !Finite(w.x1) || !Finite(w.y1)) {
    return "frame.world has a non-finite coordinate: give the world rectangle in metres";
  }
  if (!(w.Width() > 0.0) || !(w.Height() > 0.0)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "frame.world is %g m x %g m: its width and height must be > 0 "
                  "(x1 > x0, y1 > y0, in metres)",
                  w.Width(), w.Height());
    return buf;
  }
  if (f.grid) {
    const ScalarGrid& g = *f.grid;
    if (g.nx <= 0 || g.ny <= 0 || g.nx > 8192 || g.ny > 8192) {
      return "frame.grid: nx and ny must be in [1, 8192] (got " + std::to_string(g.nx) + " x " +
             std::to_string(g.ny) + ")";
    }
    if (g.values.size() != static_cast<size_t>(g.nx) * g.ny) {
      return "frame.grid: values has " + std::to_string(g.values.size()) +
             " entries, nx * ny = " + std::to_string(static_cast<size_t>(g.nx) * g.ny);
    }
    if (!(g.cell_w > 0.0) || !(g.cell_h > 0.0) || !Finite(g.cell_w) || !Finite(g.cell_h) ||
        !Finite(g.x0) || !Finite(g.y0)) {
      return "frame.grid: cell_w and cell_h must be finite and > 0, x0 and y0 finite";
    }
  }
  if (f.chart) {
    if (std::string e = ValidateChart(*f.chart, "frame.chart"); !e.empty()) return e;
  }
  if (!Finite(f.arrows.scale) || f.arrows.scale < 0.0) {
    return "frame.arrows.scale must be finite and >= 0";
  }
  if (!Finite(f.arrows.legend_length) || !Finite(f.arrows.legend_unit_factor)) {
    return "frame.arrows.legend_length and legend_unit_factor must be finite";
  }
  if (!Finite(f.circle_alpha)) return "frame.circle_alpha must be finite (0..1)";
  if (f.grid && !Finite(f.grid->opacity)) return "frame.grid.opacity must be finite (0..1)";
  if (f.chart && (!Finite(f.chart->inset_width) || !Finite(f.chart->inset_height))) {
    return "frame.chart.inset_width and inset_height must be finite (fractions of the plot)";
  }
  for (const Polyline& p : f.polylines) {
    if (!Finite(p.width_px) || p.width_px < 0.0) {
      return "frame.polylines: width_px must be finite and >= 0 (line '" + p.label + "')";
    }
  }
  for (const TextItem& t : f.texts) {
    if (!Finite(t.size) || t.size <= 0.0) {
      return "frame.texts: size must be finite and > 0 (text '" + t.text + "')";
    }
  }
  for (const Polygon& p : f.polygons) {
    if (!Finite(p.outline_px) || p.outline_px < 0.0) {
      return "frame.polygons: outline_px must be finite and >= 0 (polygon '" + p.label + "')";
    }
  }
  if (f.note_lines < 0 || f.note_lines > 20) {
    return "frame.note_lines must be in [0, 20] (got " + std::to_string(f.note_lines) + ")";
  }
  return "";
}

std::string ValidateCanvas(const Canvas& c) {
  if (c.columns < 1 || c.rows < 1 || c.columns > 16 || c.rows > 16) {
    return "canvas: columns and rows must be in [1, 16] (got " + std::to_string(c.columns) + " x " +
           std::to_string(c.rows) + ")";
  }
  if (c.panels.empty() && c.charts.empty()) return "canvas: no panels and no charts";
  if (!c.panels.empty() && !c.charts.empty()) {
    return "canvas: holds panels or charts, not both (" + std::to_string(c.panels.size()) +
           " panels, " + std::to_string(c.charts.size()) + " charts)";
  }
  const size_t cells = std::max(c.panels.size(), c.charts.size());
  if (cells > static_cast<size_t>(c.columns) * c.rows) {
    return "canvas: " + std::to_string(cells) + (c.panels.empty() ? " charts" : " panels") +
           " do not fit a " + std::to_string(c.columns) + " x " + std::to_string(c.rows) + " grid";
  }
  for (size_t i = 0; i < c.panels.size(); ++i) {
    if (std::string e = ValidateFrame(c.panels[i]); !e.empty()) {
      return "canvas panel " + std::to_string(i + 1) + ": " + e;
    }
  }
  if (c.note_lines < 0 || c.note_lines > 20) {
    return "canvas.note_lines must be in [0, 20] (got " + std::to_string(c.note_lines) + ")";
  }
  for (const TextItem& t : c.texts) {
    if (!Finite(t.size) || t.size <= 0.0) {
      return "canvas.texts: size must be finite and > 0 (text '" + t.text + "')";
    }
  }
  if (c.chart) {
    if (std::string e = ValidateChart(*c.chart, "canvas.chart"); !e.empty()) return e;
  }
  for (size_t i = 0; i < c.charts.size(); ++i) {
    const std::string what = "canvas chart " + std::to_string(i + 1);
    if (std::string e = ValidateChart(c.charts[i], what); !e.empty()) return e;
  }
  return "";
}

}  // namespace furrow
